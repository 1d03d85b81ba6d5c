"""The method in plain Python loops, as its pseudo-code reads: the reference for the speed-up.

The same session as ``actowl simulate SCENE --trials 1 --max-questions Q`` with the paper's
settings (R particles, the paper's IG with J pseudo-answers, UPDATE-MODEL rebuilding every
particle after each answer with the answered objects first, the shared/owned
pre-classification, the read-out and the ARI after every step), written with lists, ``math``
and one loop per index — no numpy in the method. It shares only the scene loader, the
language's pre-classification and the ARI with actowl. Its random streams are its own, so
its questions are not actowl's; the work per step is the same.

    python benchmarks/plain_loop.py [--scene exp3-laboratory] [--questions 8]

prints the whole-process wall and CPU time of this script and of ``actowl simulate`` doing
the same session, and their ratio.
"""

from __future__ import annotations

import argparse
import math
import random
import resource
import subprocess
import sys
import time


def log_t2(x, loc, scale, dof):
    """log density of a 2-D Student-t with shape matrix ``scale``."""
    a, b, c = scale[0][0], scale[0][1], scale[1][1]
    det = a * c - b * b
    d0, d1 = x[0] - loc[0], x[1] - loc[1]
    maha = (c * d0 * d0 - 2 * b * d0 * d1 + a * d1 * d1) / det
    return (
        math.lgamma((dof + 2) / 2)
        - math.lgamma(dof / 2)
        - math.log(dof * math.pi)
        - 0.5 * math.log(det)
        - 0.5 * (dof + 2) * math.log1p(maha / dof)
    )


def log_px(x, n, sx, sxx, m0, k0, v0, nu0):
    """NIW posterior predictive of a point given n points with sums sx, sxx."""
    kn = k0 + n
    mn = [(k0 * m0[i] + sx[i]) / kn for i in range(2)]
    nun = nu0 + n
    vn = [
        [v0[i][j] + sxx[i][j] + k0 * m0[i] * m0[j] - kn * mn[i] * mn[j] for j in range(2)]
        for i in range(2)
    ]
    dof = nun - 2 + 1
    f = (kn + 1) / (kn * dof)
    return log_t2(x, mn, [[vn[i][j] * f for j in range(2)] for i in range(2)], dof)


def logsumexp(values):
    m = max(values)
    if m == -math.inf:
        return -math.inf
    return m + math.log(sum(math.exp(v - m) for v in values))


class Particle:
    def __init__(self, N, L, K, D, W):
        self.C = [-1] * N
        self.I = [-1] * N
        self.n_l = [0] * L
        self.n_lk = [[0] * K for _ in range(L)]
        self.n_ld = [[0] * D for _ in range(L)]
        self.tok = [0] * L
        self.n_lw = [[0.0] * W for _ in range(L)]
        self.n_k = [0] * K
        self.sx = [[0.0, 0.0] for _ in range(K)]
        self.sxx = [[[0.0, 0.0], [0.0, 0.0]] for _ in range(K)]
        self.n = 0
        self.log_w = 0.0
        self.log_joint = 0.0

    def copy(self):
        p = Particle.__new__(Particle)
        p.C, p.I, p.n_l, p.tok, p.n_k = self.C[:], self.I[:], self.n_l[:], self.tok[:], self.n_k[:]
        p.n_lk = [row[:] for row in self.n_lk]
        p.n_ld = [row[:] for row in self.n_ld]
        p.n_lw = [row[:] for row in self.n_lw]
        p.sx = [row[:] for row in self.sx]
        p.sxx = [[r[:] for r in m] for m in self.sxx]
        p.n, p.log_w, p.log_joint = self.n, self.log_w, self.log_joint
        return p

    def move(self, m, obj, l, k, sign):
        self.n_l[l] += sign
        self.n_lk[l][k] += sign
        for d in obj["active"]:
            self.n_ld[l][d] += sign
        self.tok[l] += sign * len(obj["active"])
        if obj["answer"] >= 0:
            self.n_lw[l][obj["answer"]] += sign * obj["count"]
        x = obj["x"]
        self.n_k[k] += sign
        for i in range(2):
            self.sx[k][i] += sign * x[i]
            for j in range(2):
                self.sxx[k][i][j] += sign * x[i] * x[j]
        self.n += sign


class Model:
    def __init__(self, scene, L, K, w_pos, w_att, w_ans):
        from actowl.core.features import build_features

        f = build_features(scene)
        self.N, self.L, self.K = len(scene.objects), L, K
        self.D = int(f.attributes.shape[1])
        self.W = len(scene.answer_words)
        self.words = scene.answer_words
        self.w_pos, self.w_att, self.w_ans = w_pos, w_att, w_ans
        xs = f.positions.tolist()
        self.m0 = [sum(x[0] for x in xs) / len(xs), sum(x[1] for x in xs) / len(xs)]
        self.v0 = [[0.1, 0.0], [0.0, 0.1]]
        self.objects = [
            {
                "x": xs[n],
                "active": [d for d in range(self.D) if f.attributes[n, d] > 0],
                "area": int(f.fixed_area[n]),
                "answer": -1,
                "weight": 0.0,
                "count": 1.0,
            }
            for n in range(self.N)
        ]

    # log p(o | concept l) — the Pólya predictive of a multi-hot vector (alpha = 1)
    def log_po(self, p, l, obj, own=False):
        m = len(obj["active"])
        if m == 0:
            return 0.0
        sub = 1 if own else 0
        big_a = p.tok[l] - sub * m + self.D
        out = math.lgamma(m + 1)
        for d in obj["active"]:
            out += math.log(1 + p.n_ld[l][d] - sub)
        for j in range(m):
            out -= math.log(big_a + j)
        return out

    def table(self, p, obj):
        """T[l][k] for an object not in particle p's statistics."""
        L, K = self.L, self.K
        out = [[-math.inf] * K for _ in range(L)]
        ks = [obj["area"]] if obj["area"] >= 0 else range(K)
        for l in range(L):
            prior = math.log(p.n_l[l] + 5.0 / L) - math.log(p.n + 5.0)
            att = self.w_att * self.log_po(p, l, obj)
            ans = 0.0
            if obj["answer"] >= 0 and obj["weight"] != 0.0:
                tot = sum(p.n_lw[l])
                ans = obj["weight"] * (
                    math.log(p.n_lw[l][obj["answer"]] + 0.01) - math.log(tot + self.W * 0.01)
                )
            for k in ks:
                phi = math.log(p.n_lk[l][k] + 1.0 / K) - math.log(p.n_l[l] + 1.0)
                px = log_px(obj["x"], p.n_k[k], p.sx[k], p.sxx[k], self.m0, 1.0, self.v0, 5.0)
                out[l][k] = prior + phi + self.w_pos * px + att + ans
        return out

    def run(self, rng, order, R):
        parts = [Particle(self.N, self.L, self.K, self.D, self.W) for _ in range(R)]
        for n in order:
            obj = self.objects[n]
            for p in parts:
                t = self.table(p, obj)
                cells = [(l, k, t[l][k]) for l in range(self.L) for k in range(self.K)]
                lse = logsumexp([v for _, _, v in cells])
                u, acc = rng.random(), 0.0
                pick = cells[-1]
                for cell in cells:
                    acc += math.exp(cell[2] - lse)
                    if acc >= u:
                        pick = cell
                        break
                p.move(n, obj, pick[0], pick[1], +1)
                p.C[n], p.I[n] = pick[0], pick[1]
                p.log_w += lse
                p.log_joint += pick[2]
            weights = normalised([p.log_w for p in parts])
            if 1.0 / sum(w * w for w in weights) < R / 2:
                parts = systematic(rng, parts, weights)
        return parts

    def concept_posterior(self, p, n, with_answer):
        """p(C_n = l | everything else in particle p)."""
        obj = self.objects[n]
        q = p.copy()
        q.move(n, obj, p.C[n], p.I[n], -1)
        view = obj if with_answer else {**obj, "answer": -1}
        t = self.table(q, view)
        logits = [logsumexp(t[l]) for l in range(self.L)]
        total = logsumexp(logits)
        return [math.exp(v - total) for v in logits], q

    def word_probs(self, p):
        return [
            [(p.n_lw[l][w] + 0.01) / (sum(p.n_lw[l]) + self.W * 0.01) for w in range(self.W)]
            for l in range(self.L)
        ]


def normalised(log_w):
    total = logsumexp(log_w)
    return [math.exp(v - total) for v in log_w]


def systematic(rng, parts, weights):
    R = len(parts)
    u = rng.random()
    out, cdf, i = [], weights[0], 0
    for j in range(R):
        point = (u + j) / R
        while cdf < point and i < R - 1:
            i += 1
            cdf += weights[i]
        out.append(parts[i].copy())
    for p in out:
        p.log_w = 0.0
    return out


def session(scene_name, questions, R, J, seed):
    from actowl.cli.common import resolve_scene
    from actowl.experiments.metrics import ownership_ari
    from actowl.experiments.simulation import class_priors
    from actowl.scenes.scene import SHARED

    scene = resolve_scene(scene_name)
    L = scene.model.concepts or len(scene.owners) + 1
    K = scene.model.position_components or len(scene.areas) or L
    w = scene.model.weights
    weights = (1.0, 1.0, 5.0) if w is None else (w.position, w.attribute, w.answer)
    model = Model(scene, L, K, *weights)
    truth = scene.ground_truth()
    ids = scene.object_ids
    rng = random.Random(seed)
    answered: list[int] = []
    pseudo: list[int] = []

    def update():
        order = answered + [n for n in pseudo if n not in answered]
        order += [n for n in range(model.N) if n not in order]
        return model.run(rng, order, R)

    def record(parts):
        weights = normalised([p.log_w for p in parts])
        best = max(range(R), key=lambda r: parts[r].log_joint)
        right = 0
        for n in range(model.N):
            probs = [0.0] * model.W
            for r, p in enumerate(parts):
                q, _ = model.concept_posterior(p, n, with_answer=True)
                pw = model.word_probs(p)
                for l in range(L):
                    for u in range(model.W):
                        probs[u] += weights[r] * q[l] * pw[l][u]
            owner = model.words[max(range(model.W), key=lambda u: probs[u])]
            right += ids[n] in truth and owner == truth[ids[n]]
        return ownership_ari(truth, ids, parts[best].C), right / len(truth)

    curve = [record(update())]
    shared = model.words.index(SHARED)
    priors = class_priors(scene)
    for n, obj in enumerate(scene.objects):
        if priors.get(obj.class_, 1.0) < 0.5:
            model.objects[n].update(answer=shared, weight=model.w_ans)
            pseudo.append(n)
    parts = update()
    curve.append(record(parts))
    for _ in range(questions):
        candidates = [n for n in range(model.N) if n not in answered and n not in pseudo]
        weights = normalised([p.log_w for p in parts])
        best, best_ig = None, -math.inf
        for a in candidates:
            preds = []
            for p in parts:
                q, _ = model.concept_posterior(p, a, with_answer=False)
                pw = model.word_probs(p)
                preds.append([sum(q[l] * pw[l][u] for l in range(L)) for u in range(model.W)])
            mix = [sum(weights[r] * preds[r][u] for r in range(R)) for u in range(model.W)]
            ig = 0.0
            for r in range(R):
                for _ in range(J):
                    u = rng.choices(range(model.W), weights=preds[r])[0]
                    ig += weights[r] * math.log(preds[r][u] / mix[u]) / J
            if ig > best_ig:
                best, best_ig = a, ig
        assert best is not None
        model.objects[best].update(answer=model.words.index(truth[ids[best]]), weight=model.w_ans)
        answered.append(best)
        parts = update()
        curve.append(record(parts))
    return curve


def timed(cmd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", default="exp3-laboratory")
    parser.add_argument("--questions", type=int, default=8)
    parser.add_argument("--particles", type=int, default=100)
    parser.add_argument("--repeat", type=int, default=3, help="Runs of actowl simulate.")
    parser.add_argument("--inner", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.inner:
        curve = session(args.scene, args.questions, args.particles, 10, 0)
        for step, (ari, acc) in enumerate(curve, start=-1):
            print(f"step {step:2d}  ARI {ari:.3f}  accuracy {acc:.3f}")
        return
    plain = timed(
        [
            sys.executable,
            __file__,
            "--inner",
            "--scene",
            args.scene,
            "--questions",
            str(args.questions),
            "--particles",
            str(args.particles),
        ]
    )
    cmd = [
        sys.executable,
        "-m",
        "actowl.cli",
        "simulate",
        args.scene,
        "--trials",
        "1",
        "--max-questions",
        str(args.questions),
        "--particles",
        str(args.particles),
        "--json",
    ]
    runs = sorted(timed(cmd) for _ in range(args.repeat))
    fast = runs[len(runs) // 2]
    print(f"{'':24s} {'wall s':>8s} {'CPU s':>8s}")
    print(f"{'plain loops':24s} {plain[0]:8.2f} {plain[1]:8.2f}")
    print(f"{'actowl simulate':24s} {fast[0]:8.2f} {fast[1]:8.2f}")
    print(f"{'ratio':24s} {plain[0] / fast[0]:8.1f} {plain[1] / fast[1]:8.1f}")


if __name__ == "__main__":
    main()
