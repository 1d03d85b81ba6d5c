"""From a scene to the arrays the model sees: positions, attribute vectors, fixed areas.

The attribute vector o_n concatenates a class one-hot (over the classes present, in order of
first appearance), colour (6), size (3) and shape (3) — 9 classes give 21 dimensions as in the
paper's Experiment 1. Ablations change only which inputs the model sees (docs/method.md).

Objects may carry a visual embedding (docs/scenes.md); the model sees its projection onto
the scene's first few principal components (:func:`project_embeddings`, fitted once per
scene), whitened, as a continuous modality of its own (docs/method.md, "Embeddings").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from actowl.core.spec import ABLATIONS
from actowl.scenes.scene import COLORS, SHAPES, SIZES, Scene, SceneError


@dataclass(frozen=True)
class Features:
    """What the model observes about every object.

    Attributes
    ----------
    positions : array of shape (N, 2)
        x_n in metres.
    attributes : array of shape (N, D)
        Multi-hot o_n (D may be 0 when attributes are ablated).
    blocks : dict of str -> slice
        Where each block (class, color, size, shape) sits in o_n; absent blocks are missing.
    fixed_area : array of shape (N,) of int
        The fixed position component i_n, or −1 where i_n is latent.
    n_components : int
        K, the number of position components.
    use_position : bool
        False for the attribute-only ablation: no x_n and no i_n.
    embeddings : array of shape (N, d) or None
        The projected embedding e_n (:func:`project_embeddings`); a row of NaN for an object
        without one. None when no two objects have embeddings that differ (d = 0).
    """

    positions: np.ndarray
    attributes: np.ndarray
    blocks: dict[str, slice]
    fixed_area: np.ndarray
    n_components: int
    use_position: bool
    embeddings: np.ndarray | None = None

    @property
    def n_objects(self) -> int:
        return int(self.positions.shape[0])

    @property
    def n_dims(self) -> int:
        return int(self.attributes.shape[1])

    @property
    def active(self) -> tuple[np.ndarray, np.ndarray]:
        """Padded active attribute indices (N, M) and counts (N,); padding index is D."""
        counts = self.attributes.sum(axis=1).astype(int)
        m = max(1, int(counts.max(initial=0)))
        idx = np.full((self.n_objects, m), self.n_dims, dtype=int)
        for n in range(self.n_objects):
            nz = np.flatnonzero(self.attributes[n])
            idx[n, : nz.size] = nz
        return idx, counts


def attribute_vector(scene: Scene) -> tuple[np.ndarray, dict[str, slice]]:
    """The full multi-hot attribute matrix of shape (N, n_classes + 12) and its blocks."""
    classes = scene.classes
    vocab = {"class": classes, "color": list(COLORS), "size": list(SIZES), "shape": list(SHAPES)}
    blocks: dict[str, slice] = {}
    start = 0
    for name, values in vocab.items():
        blocks[name] = slice(start, start + len(values))
        start += len(values)
    out = np.zeros((len(scene.objects), start), dtype=float)
    for n, obj in enumerate(scene.objects):
        out[n, blocks["class"].start + classes.index(obj.class_)] = 1.0
        for name, value in (("color", obj.color), ("size", obj.size), ("shape", obj.shape)):
            if value is not None:
                out[n, blocks[name].start + vocab[name].index(value)] = 1.0
    return out, blocks


#: The most principal components of the embeddings the model sees. A concept's embeddings are
#: one Normal-inverse-Wishart with d means and d(d + 1)/2 covariance entries, learned from the
#: objects one owner has (about ten in the paper's scenes and the generated homes): d = 4
#: keeps those 14 numbers near the objects that inform them. Fewer are kept when fewer stand
#: above the noise (:func:`signal_rank`). Other caps (2, 8) are not measured.
EMBEDDING_COMPONENTS = 4


def signal_rank(singular_values: np.ndarray, shape: tuple[int, int]) -> int:
    """How many singular values of a noisy (n, D) matrix stand above its noise.

    Gavish and Donoho's hard threshold for a low-rank matrix plus white noise of unknown
    level (IEEE Trans. Inf. Theory 60(8), 2014): τ = ω(β) · median(S) with β = min/max of the
    shape and ω(β) ≈ 0.56 β³ − 0.95 β² + 1.82 β + 1.43, their approximation. Pure noise gives
    0: no singular value of white noise exceeds the bulk's edge the median locates. ``shape``
    is that of the centred matrix less one row (centring removes one degree of freedom).
    """
    m = min(shape)
    if m < 1:
        return 0
    sv = np.sort(np.asarray(singular_values, dtype=float))[::-1][:m]
    beta = m / max(shape)
    omega = 0.56 * beta**3 - 0.95 * beta**2 + 1.82 * beta + 1.43
    return int(np.sum(sv > omega * np.median(sv)))


def project_embeddings(
    raw: np.ndarray, components: int = EMBEDDING_COMPONENTS
) -> np.ndarray | None:
    """The embeddings of a scene on their first principal components, whitened.

    Fitted once per scene, on the N_e objects that have an embedding: centred on their mean,
    the SVD E − ē = U S Vᵀ gives the directions; d = min(``components``, rank, r) of them are
    kept: the rank counts singular values above S_max · max(shape) · ε (numpy's
    ``matrix_rank`` rule), r those that stand above the noise (:func:`signal_rank` of the
    (N_e − 1) × D centred matrix), so embeddings that carry no structure give d = 0, no
    modality. Each direction's sign is fixed so that its largest loading (the first of equal
    ones) is positive, so the projection does not depend on the SVD routine's signs; each
    coordinate is divided by its standard deviation over the scene, S_j / √N_e, so the
    projected embeddings have unit variance along every kept direction whatever the
    encoder's scale.

    Parameters
    ----------
    raw : array of shape (N, D)
        One row per object; a row of NaN for an object without an embedding.

    Returns
    -------
    array of shape (N, d), rows of NaN kept, or None when d = 0 (fewer than two objects
    with embeddings, or no direction above the noise).
    """
    has = np.isfinite(raw).all(axis=1)
    e = raw[has]
    if e.shape[0] < 2:
        return None
    centred = e - e.mean(axis=0)
    _, sv, vt = np.linalg.svd(centred, full_matrices=False)
    tol = sv[0] * max(centred.shape) * np.finfo(float).eps if sv.size else 0.0
    rank = int(np.sum(sv > tol))  # numpy's matrix_rank rule: what rounding leaves is not signal
    d = min(int(components), rank, signal_rank(sv, (e.shape[0] - 1, e.shape[1])))
    if d == 0:
        return None
    vt = vt[:d]
    top = np.argmax(np.abs(vt), axis=1)
    vt = vt * np.sign(vt[np.arange(d), top])[:, None]
    out = np.full((raw.shape[0], d), np.nan)
    out[has] = (centred @ vt.T) / (sv[:d] / np.sqrt(e.shape[0]))
    return out


def embedding_matrix(scene: Scene) -> np.ndarray | None:
    """The raw embeddings (N, D), NaN rows where an object has none; None when none has one."""
    dims = {len(o.embedding) for o in scene.objects if o.embedding is not None}
    if not dims:
        return None
    out = np.full((len(scene.objects), dims.pop()), np.nan)
    for n, obj in enumerate(scene.objects):
        if obj.embedding is not None:
            out[n] = obj.embedding
    return out


def build_features(
    scene: Scene, *, n_components: int | None = None, ablation: str | None = None
) -> Features:
    """Build the model's inputs from a scene.

    Parameters
    ----------
    scene : Scene
    n_components : int, optional
        K; default: the scene's ``model.position_components``, else the number of areas,
        else the number of concepts (docs/method.md / docs/interface.md §1).
    ablation : {"color-only", "position-only", "attribute-only"}, optional
        color-only keeps the colour block of o_n; position-only drops o_n; attribute-only
        drops x_n and i_n.
    """
    if ablation is not None and ablation not in ABLATIONS:
        raise ValueError(f"unknown ablation {ablation!r} (expected one of {', '.join(ABLATIONS)})")
    positions = np.array([[o.x, o.y] for o in scene.objects], dtype=float)
    attributes, blocks = attribute_vector(scene)
    if ablation == "color-only":
        attributes = attributes[:, blocks["color"]]
        blocks = {"color": slice(0, attributes.shape[1])}
    elif ablation == "position-only":
        attributes = np.zeros((len(scene.objects), 0))
        blocks = {}
    area_names = [a.name for a in scene.areas]
    fixed = np.array(
        [area_names.index(o.area) if o.area is not None else -1 for o in scene.objects], dtype=int
    )
    k = n_components or scene.model.position_components or len(area_names)
    if not k:
        k = scene.model.concepts or len(scene.owners) + 1
    if area_names and k < len(area_names):
        raise SceneError(
            [f"model.position_components: {k} is fewer than the {len(area_names)} declared areas"]
        )
    use_position = ablation != "attribute-only"
    if not use_position:
        fixed = np.full(len(scene.objects), -1, dtype=int)
        k = 1
    raw = embedding_matrix(scene)
    return Features(
        positions=positions,
        attributes=attributes,
        blocks=blocks,
        fixed_area=fixed,
        n_components=int(k),
        use_position=use_position,
        embeddings=None if raw is None else project_embeddings(raw),
    )
