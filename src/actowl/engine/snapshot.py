"""The learner as data: a snapshot that holds arrays and JSON, never code.

A store keeps its live learner as a snapshot (:mod:`actowl.app.store`), and a store file is
something people copy, mail and attach to bug reports: reading one must never run anything it
names. So a snapshot is not a pickle. It is a ``.npz`` archive (numpy's format, uncompressed
members) of

* ``tree``: the UTF-8 JSON of the learner's object graph, ``{"format": "actowl-learner",
  "version": 1, "root": node}``;
* ``a0``, ``a1``, …: the numeric arrays the tree names, each an ``.npy`` member (bool, integer
  or floating dtypes only; the header is checked before the data is read, and an object
  array, numpy's way to a pickle, is refused).

The tree's one schema, checked while it is read (:func:`loads`). A node is JSON ``null``, a
boolean, an integer, a string, a finite number, a JSON array (a list of nodes), or a JSON
object with exactly one member, whose name says what the value is:

===========================  ==================================================================
``{"tuple": [n, ...]}``      also ``set``, ``frozenset``
``{"dict": [[k, v], ...]}``  keys and values are nodes; ``proxy`` is a read-only mapping
``{"float": "nan"}``         a number JSON cannot write: ``nan``, ``inf``, ``-inf``
``{"slice": [a, b, c]}``     start, stop and step: integers or null
``{"array": k}``             member ``ak`` of the archive, named once
``{"scalar": [d, v]}``       a numpy scalar: dtype ``d`` (as ``"<f8"``) and value ``v``
``{"object": [c, {...}]}``   class ``c`` of :data:`CLASSES`, its attributes (or dataclass
                             fields) by name; every one of them, no other
``{"model": [c, {...}]}``    a scene model of :data:`CLASSES`, its fields by name (validated
                             by the model, as a scene file is)
``{"enum": [c, v]}``         member ``v`` of enum ``c`` of :data:`CLASSES`
``{"generator": [b, s]}``    a ``numpy.random.Generator`` on bit generator ``b`` in state ``s``
``{"ref": n}``               the value of node ``n`` again (the same object, as in the learner)
===========================  ==================================================================

Nodes are numbered in document order: every JSON array and every JSON object but ``ref`` takes
the next number. A class is named only through the explicit table :data:`CLASSES`, never by a
module path; an object is made with ``object.__new__`` and given its attributes, and the values
must have the types its fields declare. Nothing named by the data is imported or called (the
scene models' own validators and an enum's value lookup run, as for a scene file).
Anything else — an unknown name, a missing or extra attribute, a wrong type, an object or
structured dtype, a compressed or oversized member, a pickle — raises :class:`SnapshotError`,
and the store rebuilds the learner from its log.

:func:`dump_learner` and :func:`load_learner` are the learner's entry points; :func:`dumps`
and :func:`loads` take any value made of the parts above.
"""

from __future__ import annotations

import io
import json
import math
import re
import zipfile
from collections.abc import Mapping
from dataclasses import fields, is_dataclass
from enum import Enum
from types import MappingProxyType
from typing import Any

import numpy as np
from pydantic import BaseModel, ValidationError

from actowl.core.features import Features
from actowl.core.filter import ModelSpec, Observations, ParticleState
from actowl.core.spec import Hyperparameters
from actowl.core.streams import Stream
from actowl.engine.learner import Learner
from actowl.engine.settings import FrozenWeights, Settings
from actowl.engine.state import Prediction, Record
from actowl.engine.update import LearnerState, Model, UpdateInfo
from actowl.policies.answers import AnswerModel
from actowl.policies.sharedness import Sharedness
from actowl.scenes.scene import (
    Area,
    Furniture,
    ModelOverrides,
    Profile,
    Scene,
    SceneObject,
    Weights,
)

FORMAT = "actowl-learner"
VERSION = 1
#: The deepest nesting a snapshot may have (the learner's is about ten).
MAX_DEPTH = 64
#: Array dtypes a snapshot may hold: booleans, integers and floating point numbers.
DTYPE_KINDS = "biuf"

#: Every class a snapshot may hold, by the name it is written under.
CLASSES: Mapping[str, type] = MappingProxyType(
    {
        cls.__name__: cls
        for cls in (
            Learner,
            Model,
            LearnerState,
            UpdateInfo,
            Settings,
            FrozenWeights,
            Hyperparameters,
            Record,
            Prediction,
            Features,
            ModelSpec,
            Observations,
            ParticleState,
            AnswerModel,
            Sharedness,
            Scene,
            SceneObject,
            Area,
            Furniture,
            ModelOverrides,
            Profile,
            Weights,
            Stream,
        )
    }
)
_NAMES = {cls: name for name, cls in CLASSES.items()}

#: The attributes of the classes that are neither dataclasses nor models, with their types.
_ARRAY_OR_NONE = (np.ndarray, type(None))
ATTRIBUTES: Mapping[type, Mapping[str, tuple[type, ...]]] = MappingProxyType(
    {
        Learner: {
            "model": (Model,),
            "seed": (int,),
            "value": (LearnerState,),
            "last_update": (UpdateInfo,),
            "_spec": (ModelSpec,),
            "_loo_cache": _ARRAY_OR_NONE,
            "_probs_cache": _ARRAY_OR_NONE,
            "_predictive_memory": _ARRAY_OR_NONE,
        },
        FrozenWeights: {"_items": (dict,)},
    }
)
#: Attributes written as None: work memory the learner allocates again when it needs it.
TRANSIENT: Mapping[type, frozenset[str]] = MappingProxyType(
    {Learner: frozenset({"_predictive_memory"})}
)

#: The bit generators a ``numpy.random.Generator`` in a snapshot may run on.
BIT_GENERATORS: Mapping[str, type] = MappingProxyType(
    {
        cls.__name__: cls
        for cls in (
            np.random.PCG64,
            np.random.PCG64DXSM,
            np.random.Philox,
            np.random.SFC64,
            np.random.MT19937,
        )
    }
)
_NON_FINITE = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}
_MEMBER = re.compile(r"a(0|[1-9][0-9]*)\.npy")


class SnapshotError(ValueError):
    """A value that cannot be written as a snapshot, or bytes that are not a valid one."""

    def __init__(self, message: str):
        super().__init__(message)
        self.message = message
        self.where: list[str] = []

    def __str__(self) -> str:
        if not self.where:
            return self.message
        return f"{''.join(reversed(self.where)).lstrip('.')}: {self.message}"


class OldSnapshot(SnapshotError):
    """A snapshot in a format this actowl no longer reads (a pickle: code, not data)."""


def dump_learner(learner: Learner) -> bytes:
    """The learner as snapshot bytes (:func:`load_learner` reads them).

    Raises
    ------
    SnapshotError
        When the learner holds something the format does not know (then there is no snapshot
        and the store rebuilds the learner from its log).
    """
    if type(learner) is not Learner:
        raise SnapshotError(f"not a learner: {type(learner).__name__}")
    return dumps(learner)


def load_learner(data: bytes) -> Learner:
    """The learner of snapshot bytes :func:`dump_learner` wrote.

    Raises
    ------
    OldSnapshot
        For a pickle (an earlier actowl's snapshot): it is never read.
    SnapshotError
        For anything else that is not a valid snapshot of a learner; never anything else.
    """
    learner = loads(data)
    if type(learner) is not Learner:
        raise SnapshotError(f"the snapshot holds a {type(learner).__name__}, not a learner")
    # a state is a value: its arrays read-only, as an update leaves them
    out = Learner.of_state(learner.model, learner.seed, learner.value, learner.last_update)
    for cache in (learner._loo_cache, learner._probs_cache):
        if cache is not None:
            cache.flags.writeable = False
    out._loo_cache, out._probs_cache = learner._loo_cache, learner._probs_cache
    return out


def dumps(value: Any) -> bytes:
    """``value`` as snapshot bytes: an ``.npz`` of the JSON tree and the arrays."""
    writer = _Writer()
    root = writer.node(value, 0)
    tree = json.dumps(
        {"format": FORMAT, "version": VERSION, "root": root},
        allow_nan=False,
        separators=(",", ":"),
    ).encode("utf-8")
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_STORED, allowZip64=True) as zf:
        _write_member(zf, "tree", np.frombuffer(tree, dtype=np.uint8))
        for k, array in enumerate(writer.arrays):
            _write_member(zf, f"a{k}", array)
    return buf.getvalue()


def loads(data: bytes) -> Any:
    """The value of snapshot bytes, validated as it is read.

    Raises
    ------
    OldSnapshot, SnapshotError
        As :func:`load_learner`.
    """
    data = bytes(data)
    if is_pickle(data):
        raise OldSnapshot("a pickle (an earlier actowl's format, code rather than data)")
    if not data.startswith(b"PK\x03\x04"):
        raise SnapshotError("not a snapshot (no .npz archive)")
    try:
        reader = _Reader(data)
        doc = reader.tree()
        value = reader.node(doc["root"], 0)
        reader.finish()
    except SnapshotError:
        raise
    except Exception as exc:  # numpy's, zipfile's, an enum's or a bit generator's refusal
        raise SnapshotError(f"{type(exc).__name__}: {exc}") from None
    return value


def is_pickle(data: bytes) -> bool:
    """Whether ``data`` looks like a pickle (protocol 2 or later, as earlier actowl versions
    wrote their snapshots); it is only looked at, never read."""
    return data[:1] == b"\x80"


# ------------------------------------------------------------------------------------------
# Writing
# ------------------------------------------------------------------------------------------
def _write_member(zf: zipfile.ZipFile, name: str, array: np.ndarray) -> None:
    # a fixed time stamp: the same learner gives the same bytes
    info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
    with zf.open(info, "w", force_zip64=True) as f:
        np.lib.format.write_array(f, array, allow_pickle=False)


def _float(value: float) -> Any:
    if math.isfinite(value):
        return value
    return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")


class _Writer:
    def __init__(self) -> None:
        self.arrays: list[np.ndarray] = []
        self.count = 0
        # id → (node number, the object, kept alive so that its id is not reused)
        self.memo: dict[int, tuple[int, Any]] = {}

    def _number(self, value: Any = None) -> int:
        n = self.count
        self.count += 1
        if value is not None:
            self.memo[id(value)] = (n, value)
        return n

    def child(self, value: Any, where: str, depth: int) -> Any:
        try:
            return self.node(value, depth + 1)
        except SnapshotError as exc:
            exc.where.append(where)
            raise

    def items(self, mapping: Mapping[Any, Any], depth: int) -> list[list[Any]]:
        return [
            [self.child(k, ".key", depth), self.child(v, f"[{k!r}]", depth)]
            for k, v in mapping.items()
        ]

    def node(self, value: Any, depth: int) -> Any:
        t = type(value)
        if value is None or t is bool or t is str or t is int:
            return value
        if t is float:
            if math.isfinite(value):
                return value
            self._number()
            return {"float": _float(value)}
        if depth > MAX_DEPTH:
            raise SnapshotError(f"nested deeper than {MAX_DEPTH}")
        seen = self.memo.get(id(value))
        if seen is not None:
            return {"ref": seen[0]}
        if t is list:
            self._number(value)
            return [self.child(v, f"[{i}]", depth) for i, v in enumerate(value)]
        if t in (tuple, set, frozenset):
            self._number(value)
            tag = t.__name__
            return {tag: [self.child(v, f"[{i}]", depth) for i, v in enumerate(value)]}
        if t is dict:
            self._number(value)
            return {"dict": self.items(value, depth)}
        if t is MappingProxyType:
            self._number(value)
            return {"proxy": self.items(value, depth)}
        if t is slice:
            self._number()
            parts = (value.start, value.stop, value.step)
            if not all(p is None or type(p) is int for p in parts):
                raise SnapshotError("a slice of anything but integers")
            return {"slice": list(parts)}
        if t is np.ndarray:
            _check_dtype(value.dtype)
            self._number(value)
            self.arrays.append(value)
            return {"array": len(self.arrays) - 1}
        if isinstance(value, np.generic):
            _check_dtype(value.dtype)
            self._number()
            item = value.item()
            return {"scalar": [value.dtype.str, _float(item) if type(item) is float else item]}
        if t is np.random.Generator:
            bits = value.bit_generator
            kind, state = type(bits).__name__, bits.state
            if BIT_GENERATORS.get(kind) is not type(bits):
                raise SnapshotError(f"a generator on an unknown bit generator {kind}")
            self._number(value)
            return {"generator": [kind, self.child(state, ".state", depth)]}
        name = _NAMES.get(t)
        if name is None:
            raise SnapshotError(f"a {t.__module__}.{t.__qualname__} is not part of a snapshot")
        if issubclass(t, Enum):
            self._number()
            return {"enum": [name, value.value]}
        self._number(value)
        if issubclass(t, BaseModel):
            out = {
                info.alias or key: self.child(getattr(value, key), f".{key}", depth)
                for key, info in t.model_fields.items()
            }
            return {"model": [name, out]}
        declared = _attributes(t)
        present = set(vars(value))
        if present != set(declared):
            odd = sorted(present ^ set(declared))
            raise SnapshotError(f"{name} has attributes the format does not know: {odd}")
        transient = TRANSIENT.get(t, frozenset())
        attrs = {
            key: None if key in transient else self.child(getattr(value, key), f".{key}", depth)
            for key in declared
        }
        return {"object": [name, attrs]}


# ------------------------------------------------------------------------------------------
# Reading
# ------------------------------------------------------------------------------------------
_PENDING = object()


def _check_dtype(dtype: np.dtype[Any]) -> None:
    if dtype.kind not in DTYPE_KINDS or dtype.fields is not None or dtype.subdtype is not None:
        raise SnapshotError(f"an array of dtype {dtype} (only bool, integer and float)")
    if not dtype.isnative:
        raise SnapshotError(f"an array of dtype {dtype} (not in this machine's byte order)")


def _no_constant(name: str) -> Any:
    raise SnapshotError(f"{name} in the JSON tree")


class _Reader:
    def __init__(self, data: bytes):
        self.zip = zipfile.ZipFile(io.BytesIO(data))
        infos = self.zip.infolist()
        names = [i.filename for i in infos]
        if len(set(names)) != len(names) or "tree.npy" not in names:
            raise SnapshotError("the archive's members are not a snapshot's")
        arrays = [n for n in names if n != "tree.npy"]
        numbers = {int(n[1:-4]) for n in arrays if _MEMBER.fullmatch(n)}
        if numbers != set(range(len(arrays))):
            raise SnapshotError("the archive's members are not a snapshot's")
        if any(i.compress_type != zipfile.ZIP_STORED for i in infos):
            raise SnapshotError("a compressed member (a snapshot's are stored as they are)")
        if sum(i.file_size for i in infos) > len(data):
            raise SnapshotError("members larger than the archive")
        self.infos = {i.filename: i for i in infos}
        self.n_arrays = len(arrays)
        self.read: set[int] = set()
        self.slots: list[Any] = []

    def member(self, name: str) -> np.ndarray:
        """An ``.npy`` member, its header checked against its size before it is read."""
        raw = self.zip.read(self.infos[name])
        f = io.BytesIO(raw)
        version = np.lib.format.read_magic(f)
        if version == (1, 0):
            shape, fortran, dtype = np.lib.format.read_array_header_1_0(f)
        elif version == (2, 0):
            shape, fortran, dtype = np.lib.format.read_array_header_2_0(f)
        else:
            raise SnapshotError(f"{name}: .npy version {version}")
        _check_dtype(dtype)  # numbers only: an object array (a pickle) is never read
        if not all(type(s) is int and s >= 0 for s in shape):
            raise SnapshotError(f"{name}: shape {shape}")
        count = math.prod(shape)
        if len(raw) - f.tell() != count * dtype.itemsize:
            raise SnapshotError(f"{name}: its size does not match its shape")
        flat = np.frombuffer(raw, dtype=dtype, count=count, offset=f.tell())
        array = flat.reshape(shape[::-1]).T if fortran else flat.reshape(shape)
        return array.copy(order="K")  # writable, its own memory

    def tree(self) -> dict[str, Any]:
        raw = self.member("tree.npy")
        if raw.dtype != np.uint8 or raw.ndim != 1:
            raise SnapshotError("the tree is not UTF-8 text")
        doc = json.loads(raw.tobytes().decode("utf-8"), parse_constant=_no_constant)
        if type(doc) is not dict or set(doc) != {"format", "version", "root"}:
            raise SnapshotError("the tree has no format, version and root")
        if doc["format"] != FORMAT or doc["version"] != VERSION:
            raise SnapshotError(f"format {doc['format']!r} version {doc['version']!r}")
        return doc

    def finish(self) -> None:
        if len(self.read) != self.n_arrays:
            raise SnapshotError("the archive holds arrays the tree does not name")

    def _number(self) -> int:
        self.slots.append(_PENDING)
        return len(self.slots) - 1

    def child(self, x: Any, where: str, depth: int) -> Any:
        try:
            return self.node(x, depth + 1)
        except SnapshotError as exc:
            exc.where.append(where)
            raise

    def nodes(self, x: Any, depth: int) -> list[Any]:
        if type(x) is not list:
            raise SnapshotError("expected a list of nodes")
        return [self.child(v, f"[{i}]", depth) for i, v in enumerate(x)]

    def pairs(self, x: Any, depth: int) -> dict[Any, Any]:
        if type(x) is not list:
            raise SnapshotError("expected a list of [key, value] pairs")
        out: dict[Any, Any] = {}
        for pair in x:
            if type(pair) is not list or len(pair) != 2:
                raise SnapshotError("expected a [key, value] pair")
            key = self.child(pair[0], ".key", depth)
            try:
                hash(key)
            except TypeError:
                raise SnapshotError(f"an unhashable key ({type(key).__name__})") from None
            out[key] = self.child(pair[1], f"[{key!r}]", depth)
        return out

    def node(self, x: Any, depth: int) -> Any:
        t = type(x)
        if x is None or t is bool or t is str or t is int:
            return x
        if t is float:
            if not math.isfinite(x):  # 1e999: JSON's way to an infinity
                raise SnapshotError("a non-finite number outside a float node")
            return x
        if depth > MAX_DEPTH:
            raise SnapshotError(f"nested deeper than {MAX_DEPTH}")
        if t is list:
            n = self._number()
            out: list[Any] = []
            self.slots[n] = out
            out.extend(self.nodes(x, depth))
            return out
        if t is not dict or len(x) != 1:
            raise SnapshotError("a JSON object that is not one tagged value")
        ((tag, arg),) = x.items()
        if tag == "ref":
            if type(arg) is not int or not 0 <= arg < len(self.slots):
                raise SnapshotError(f"a reference to no node ({arg!r})")
            value = self.slots[arg]
            if value is _PENDING:
                raise SnapshotError(f"a reference to node {arg} from inside it")
            return value
        n = self._number()
        value = self.tagged(tag, arg, n, depth)
        self.slots[n] = value
        return value

    def tagged(self, tag: str, arg: Any, n: int, depth: int) -> Any:
        if tag == "tuple":
            return tuple(self.nodes(arg, depth))
        if tag in ("set", "frozenset"):
            items = self.nodes(arg, depth)
            try:
                return set(items) if tag == "set" else frozenset(items)
            except TypeError:
                raise SnapshotError(f"a {tag} of unhashable values") from None
        if tag == "dict":
            out: dict[Any, Any] = {}
            self.slots[n] = out
            out.update(self.pairs(arg, depth))
            return out
        if tag == "proxy":
            return MappingProxyType(self.pairs(arg, depth))
        if tag == "float":
            if arg not in _NON_FINITE:
                raise SnapshotError(f"a float {arg!r}")
            return _NON_FINITE[arg]
        if tag == "slice":
            if type(arg) is not list or len(arg) != 3:
                raise SnapshotError("a slice is [start, stop, step]")
            if not all(p is None or type(p) is int for p in arg):
                raise SnapshotError("a slice of anything but integers")
            return slice(*arg)
        if tag == "array":
            if type(arg) is not int or not 0 <= arg < self.n_arrays or arg in self.read:
                raise SnapshotError(f"array {arg!r} is not an unread member")
            self.read.add(arg)
            return self.member(f"a{arg}.npy")
        if tag == "scalar":
            return self.scalar(arg)
        if tag == "generator":
            if type(arg) is not list or len(arg) != 2 or arg[0] not in BIT_GENERATORS:
                raise SnapshotError(f"a generator on an unknown bit generator ({arg!r:.40})")
            bits = BIT_GENERATORS[arg[0]]()
            bits.state = self.child(arg[1], ".state", depth)  # checked by numpy
            return np.random.Generator(bits)
        if tag in ("object", "model", "enum"):
            if type(arg) is not list or len(arg) != 2 or type(arg[0]) is not str:
                raise SnapshotError(f"{tag} is [class name, value]")
            cls = CLASSES.get(arg[0])
            if cls is None:
                raise SnapshotError(f"an unknown class {arg[0]!r}")
            if tag == "enum":
                return self.enum(cls, arg[1])
            if tag == "model":
                return self.model(cls, arg[1], depth)
            return self.object(cls, arg[1], n, depth)
        raise SnapshotError(f"an unknown tag {tag!r}")

    def scalar(self, arg: Any) -> Any:
        if type(arg) is not list or len(arg) != 2 or type(arg[0]) is not str:
            raise SnapshotError("a scalar is [dtype, value]")
        try:
            dtype = np.dtype(arg[0])
        except TypeError:
            raise SnapshotError(f"a scalar of dtype {arg[0]!r}") from None
        _check_dtype(dtype)
        value = arg[1]
        if dtype.kind == "f" and value in _NON_FINITE:
            value = _NON_FINITE[value]
        ok = {"b": (bool,), "i": (int,), "u": (int,), "f": (float, int)}[dtype.kind]
        if type(value) not in ok:
            raise SnapshotError(f"a {dtype} scalar of {type(value).__name__}")
        return np.array(value, dtype=dtype)[()]

    def enum(self, cls: type, value: Any) -> Any:
        if not issubclass(cls, Enum) or type(value) not in (int, str):
            raise SnapshotError(f"{cls.__name__} is not an enum of {type(value).__name__}")
        return cls(value)  # a member looked up by its value

    def model(self, cls: type, values: Any, depth: int) -> Any:
        if not issubclass(cls, BaseModel) or type(values) is not dict:
            raise SnapshotError(f"{cls.__name__} is not a model of these fields")
        names = {info.alias or key for key, info in cls.model_fields.items()}
        if set(values) != names:
            raise SnapshotError(f"{cls.__name__}: fields {sorted(set(values) ^ names)}")
        data = {k: self.child(v, f".{k}", depth) for k, v in values.items()}
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            first = exc.errors()[0]
            where = ".".join(str(p) for p in first["loc"])
            raise SnapshotError(f"{cls.__name__}.{where}: {first['msg']}") from None

    def object(self, cls: type, values: Any, n: int, depth: int) -> Any:
        if issubclass(cls, BaseModel | Enum) or type(values) is not dict:
            raise SnapshotError(f"{cls.__name__} is not an object of these attributes")
        declared = _attributes(cls)
        if set(values) != set(declared):
            raise SnapshotError(f"{cls.__name__}: attributes {sorted(set(values) ^ set(declared))}")
        obj = object.__new__(cls)
        self.slots[n] = obj  # its attributes may refer to it
        transient = TRANSIENT.get(cls, frozenset())
        state: dict[str, Any] = {}
        for key, types in declared.items():
            if key in transient:
                if values[key] is not None:
                    raise SnapshotError(f"{cls.__name__}.{key} is not kept")
                state[key] = None
                continue
            value = self.child(values[key], f".{key}", depth)
            if types and not isinstance(value, types):
                raise SnapshotError(f"{cls.__name__}.{key}: a {type(value).__name__}")
            state[key] = value
        vars(obj).update(state)  # as unpickling does: no __init__, no setter, frozen or not
        return obj


# ------------------------------------------------------------------------------------------
# The classes' attributes and the types their fields declare
# ------------------------------------------------------------------------------------------
_attributes_of: dict[type, dict[str, tuple[type, ...]]] = {}


def _attributes(cls: type) -> Mapping[str, tuple[type, ...]]:
    """Attribute name → the types it may hold (empty: not checked), in writing order."""
    found = _attributes_of.get(cls)
    if found is None:
        if cls in ATTRIBUTES:
            found = dict(ATTRIBUTES[cls])
        elif is_dataclass(cls):
            found = {f.name: _declared_types(str(f.type)) for f in fields(cls)}
        else:
            raise SnapshotError(f"{cls.__name__} has no declared attributes")
        _attributes_of[cls] = found
    return found


#: Types of the annotations the learner's dataclasses use (others are not checked).
_INTEGER: tuple[type, ...] = (int, np.integer)
_ANNOTATED: dict[str, tuple[type, ...]] = {
    "None": (type(None),),
    "bool": (bool, np.bool_),
    "int": _INTEGER,
    "float": (float, np.floating, *_INTEGER),
    "str": (str,),
    "np.ndarray": (np.ndarray,),
    "tuple": (tuple,),
    "frozenset": (frozenset,),
    "dict": (dict,),
    "Mapping": (dict, MappingProxyType, FrozenWeights),
}


def _declared_types(annotation: str) -> tuple[type, ...]:
    """The types an annotation such as ``"np.ndarray | None"`` allows; () when one of its
    parts is not in :data:`_ANNOTATED` or :data:`CLASSES` (then the field is not checked)."""
    parts, level, start = [], 0, 0
    for i, ch in enumerate(annotation):
        level += ch == "["
        level -= ch == "]"
        if ch == "|" and level == 0:
            parts.append(annotation[start:i])
            start = i + 1
    parts.append(annotation[start:])
    out: list[type] = []
    for part in parts:
        base = part.strip().split("[", 1)[0]
        types = _ANNOTATED.get(base) or ((CLASSES[base],) if base in CLASSES else None)
        if types is None:
            return ()
        out.extend(types)
    return tuple(out)
