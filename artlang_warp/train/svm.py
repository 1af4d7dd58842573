"""Learning the grounding weights: a cutting-plane structural SVM (Sec. "Learning and Inference",
Eq. training_objective), γ calibration, and the endpoint classifier.

The energy is linear in w (``energy``/``features``), so with ground-truth assignments y_n the weights
solve the structured max-margin problem

    min_w,ξ  ½‖w‖² + C ξ    s.t.  (1/N) Σ_n [w·(Φ(x_n, y_n) − Φ(x_n, ŷ_n))] ≥ (1/N) Σ_n Δ(y_n, ŷ_n) − ξ
                                  for every ŷ = (ŷ_1 … ŷ_N),  ξ ≥ 0,  λ_sem, λ_sp, λ_act ≥ 0,

the 1-slack formulation (Joachims, Finley & Yu 2009), solved by cutting planes: each round finds the
most violated joint labelling by loss-augmented inference — Δ is the Hamming loss over the directive
variables (null included), added to the unary terms so the exact enumeration solver still applies —
and re-solves the QP over the working set with proxsuite. A directive whose ground truth is to
abstain among tied candidates accepts any of them or its null node; its y_n is imputed as the best
acceptable labelling under the current w (latent structural SVM, CCCP rounds).

γ (Eq. structured_margin) is then chosen on the validation split (``eval.protocol.calibrate_gamma``)
and the two-way endpoint classifier (Eq. endpoint_classifier) is fitted by cross-entropy.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ..config import DEFAULT_ACTUATION, DEFAULT_GROUNDING, SEED_ACTUATION, SEED_GROUNDING, ActuationConfig, GroundingConfig
from ..grounding.solver import solve_enumerate
from .energy import WEIGHT_NAMES, EnergyTerms, build_problem, config_from_weights, energy_terms, weights_of
from .features import FEATURE_DIM, features

__all__ = [
    "Example",
    "build_examples",
    "loss_augmented",
    "impute",
    "train_ssvm",
    "SSVMResult",
    "endpoint_dataset",
    "train_endpoint",
    "save_weights",
    "load_weights",
    "load_trained_config",
    "load_trained_actuation",
    "WEIGHTS_PATH",
    "WEIGHTS_VERSION",
]

WEIGHTS_VERSION = 1
WEIGHTS_PATH = Path(__file__).with_name("weights_v1.json")
"""The versioned file of learned weights shipped in the package."""

NONNEGATIVE = (0, 1, 2)
"""Indices of w kept ≥ 0 (λ_sem, λ_sp, λ_act): a better-matching part never scores lower."""


@dataclass
class Example:
    """One training command: its weight-free terms and, per variable, the acceptable options."""

    id: str
    terms: EnergyTerms
    accept: list[np.ndarray]
    """Per variable, (K+1,) bool: options with zero loss (the last is the null node)."""


def _acceptable(o: dict, actionable: bool, names: list[str], k: int) -> np.ndarray | None:
    acc = np.zeros(k + 1, dtype=bool)
    index = {n: i for i, n in enumerate(names)}
    if not actionable or o["status"] == "executed" or o.get("reason") == "out_of_range":
        if o["part"] not in index:
            return None
        acc[index[o["part"]]] = True
    elif o.get("reason") == "ambiguous":
        for c in o["candidates"]:
            if c in index:
                acc[index[c]] = True
        acc[k] = True
    else:  # absent referent, or an action the part cannot do: the null node
        acc[k] = True
        if o["part"] in index:
            acc[index[o["part"]]] = True
    return acc


def build_examples(records: Sequence[dict], *, encoder, assets, config: GroundingConfig = DEFAULT_GROUNDING,
                   progress: Callable | None = None) -> list[Example]:
    """Training examples from dataset records, with the typed parser's graphs (as at inference).

    Records whose parse has another directive count than the ground truth are skipped (their
    variables cannot be matched to ground-truth parts), as are variables of plural or tied directives
    (they are not in the assignment).
    """
    from ..language import parse

    out = []
    it = progress(records) if progress is not None else records
    for r in it:
        graph = parse(r["command"])
        if len(graph.directives) != len(r["outcomes"]):
            continue
        asset = assets(r["object"])
        terms = energy_terms(asset, graph, r["state"], encoder=encoder, config=config)
        if terms.n == 0:
            continue
        acc = []
        for i in terms.variables:
            a = _acceptable(r["outcomes"][i], graph.directives[i].actionable, terms.scene.names, terms.k)
            if a is None:
                break
            acc.append(a)
        else:
            out.append(Example(r["id"], terms, acc))
    return out


def _solve(ex: Example, w: np.ndarray, *, loss: bool = False, restrict: bool = False) -> list[int] | None:
    add = None
    if loss or restrict:
        add = []
        for a in ex.accept:
            v = np.where(a, 0.0, 1.0 if loss else -math.inf)
            add.append(v)
    sol = solve_enumerate(build_problem(ex.terms, w, loss=add))
    if not math.isfinite(sol.energy):
        return None
    return sol.assignment


def loss_augmented(ex: Example, w: np.ndarray) -> tuple[list[int], float]:
    """argmax_y Δ(y_n, y) + w·Φ(y) and its Hamming loss (exact enumeration)."""
    y = _solve(ex, w, loss=True)
    return y, float(sum(not ex.accept[v][o] for v, o in enumerate(y)))


def impute(ex: Example, w: np.ndarray) -> list[int] | None:
    """The best zero-loss labelling under w (None when the constraints admit none)."""
    return _solve(ex, w, restrict=True)


def _qp(planes: list[tuple[np.ndarray, float]], C: float, dim: int) -> tuple[np.ndarray, float]:
    """min ½‖w‖² + Cξ over the working set, with proxsuite's dense QP."""
    import proxsuite

    n = dim + 1
    H = np.zeros((n, n))
    H[:dim, :dim] = np.eye(dim)
    H[dim, dim] = 1e-8
    g = np.zeros(n)
    g[dim] = C
    rows, lo = [], []
    for dphi, loss in planes:
        rows.append(np.append(dphi, 1.0))
        lo.append(loss)
    for j in NONNEGATIVE:
        e = np.zeros(n)
        e[j] = 1.0
        rows.append(e)
        lo.append(0.0)
    e = np.zeros(n)
    e[dim] = 1.0
    rows.append(e)
    lo.append(0.0)
    Cm = np.asarray(rows)
    l = np.asarray(lo, dtype=np.float64)
    u = np.full(len(lo), 1e20)
    qp = proxsuite.proxqp.dense.QP(n, 0, len(lo))
    qp.settings.eps_abs = 1e-9
    qp.settings.max_iter = 10_000
    qp.init(H, g, None, None, Cm, l, u)
    qp.solve()
    z = np.asarray(qp.results.x, dtype=np.float64)
    return z[:dim], float(max(z[dim], 0.0))


@dataclass
class SSVMResult:
    w: np.ndarray
    """Learned weights, ``WEIGHT_NAMES`` order."""
    history: list[dict] = field(default_factory=list)
    """Per cutting-plane iteration: round, iteration, objective, mean loss, violation, ξ."""
    examples: int = 0
    C: float = 0.0
    seconds: float = 0.0


def train_ssvm(examples: Sequence[Example], *, C: float = 10.0, eps: float = 1e-3, max_iter: int = 60,
               rounds: int = 3, w0: np.ndarray | None = None, progress: Callable | None = None) -> SSVMResult:
    """1-slack cutting-plane structural SVM (see the module docstring)."""
    t0 = time.perf_counter()
    w = weights_of(SEED_GROUNDING) if w0 is None else np.asarray(w0, dtype=np.float64).copy()
    n = len(examples)
    if n == 0:
        raise ValueError("no training examples")
    history = []
    for rnd in range(rounds):
        truth = []
        keep = []
        for ex in examples:
            y = impute(ex, w)
            if y is not None:
                phi = features(ex.terms, y)
                if phi is not None:
                    truth.append(phi)
                    keep.append(ex)
        m = len(keep)
        truth_mean = np.mean(truth, axis=0)
        planes: list[tuple[np.ndarray, float]] = []
        xi = 0.0
        it = range(max_iter)
        if progress is not None:
            it = progress(it, desc=f"SSVM round {rnd + 1}/{rounds}")
        for t in it:
            phis, losses = [], []
            for ex in keep:
                y, loss = loss_augmented(ex, w)
                phis.append(features(ex.terms, y))
                losses.append(loss)
            dphi = truth_mean - np.mean(phis, axis=0)
            loss = float(np.mean(losses))
            violation = loss - float(w @ dphi)
            history.append({"round": rnd, "iteration": t, "objective": 0.5 * float(w @ w) + C * max(violation, xi),
                            "mean_loss": loss, "violation": violation, "xi": xi, "examples": m})
            if violation <= xi + eps:
                break
            planes.append((dphi, loss))
            w, xi = _qp(planes, C, FEATURE_DIM)
    return SSVMResult(w=w, history=history, examples=n, C=C, seconds=time.perf_counter() - t0)


# ----------------------------------------------------------------------------- endpoint classifier
def endpoint_dataset(assets: Sequence, *, config: ActuationConfig = DEFAULT_ACTUATION) -> tuple[np.ndarray, np.ndarray]:
    """(features (N, 2, 3), open state (N,)) of every joint with a known open/closed reading.

    Procedural assets carry it in ``meta["open_state"]``; other assets use the supported limit
    farther from the rest value 0 as the open state, for joints whose part is a door, drawer or lid.
    """
    from ..actuation.endpoint import endpoint_features

    X, y = [], []
    for a in assets:
        g = a.graph
        meta = a.meta or {}
        known = dict(meta.get("open_state", {})) if meta.get("procedural") else {}
        if not meta.get("procedural"):
            for j in g.movable_joints:
                label = (g.parts[j.child].label or "").lower()
                if any(w in label.split() for w in ("door", "drawer", "lid")) and j.type.value != "continuous":
                    known[j.name] = 1 if abs(j.q1) >= abs(j.q0) else 0
        for j in g.movable_joints:
            if j.name not in known:
                continue
            X.append(endpoint_features(g, j, samples=config.endpoint_samples))
            y.append(int(known[j.name]))
    return np.asarray(X, dtype=np.float64).reshape(-1, 2, 3), np.asarray(y, dtype=np.int64)


def _endpoint_probs(X: np.ndarray, w: np.ndarray) -> np.ndarray:
    logits = 10.0 * X @ w
    logits -= logits.max(axis=1, keepdims=True)
    e = np.exp(logits)
    return e / e.sum(axis=1, keepdims=True)


def train_endpoint(X: np.ndarray, y: np.ndarray, *, l2: float = 1e-2, w0=None) -> tuple[np.ndarray, dict]:
    """Weights of p(open = s) = softmax(10 φ(s)·w) (Eq. endpoint_classifier) by two-way cross-entropy
    with an L2 penalty, L-BFGS; returns (w, {loss, accuracy, margin≥0.1 fraction}). Both state orders
    enter (the classifier is permutation-equivariant, so this only symmetrises the data)."""
    from scipy.optimize import minimize

    Xs = np.concatenate([X, X[:, ::-1]])
    ys = np.concatenate([y, 1 - y])

    def f(w):
        p = _endpoint_probs(Xs, w)
        ce = -np.mean(np.log(np.maximum(p[np.arange(len(ys)), ys], 1e-300)))
        grad_logit = p.copy()
        grad_logit[np.arange(len(ys)), ys] -= 1.0
        grad = 10.0 * np.einsum("ns,nsd->d", grad_logit, Xs) / len(ys)
        return ce + l2 * float(w @ w), grad + 2 * l2 * w

    w_init = np.asarray(SEED_ACTUATION.endpoint_weights if w0 is None else w0, dtype=np.float64)
    res = minimize(f, w_init, jac=True, method="L-BFGS-B")
    return res.x, endpoint_report(X, y, res.x) | {"loss": float(res.fun)}


def endpoint_report(X: np.ndarray, y: np.ndarray, w: np.ndarray, margin: float = DEFAULT_ACTUATION.endpoint_margin) -> dict:
    """Accuracy and decisiveness (|p₁ − p₀| ≥ ``margin``) of endpoint weights on a dataset."""
    if len(y) == 0:
        return {"joints": 0, "accuracy": float("nan"), "decisive": float("nan")}
    p = _endpoint_probs(X, np.asarray(w, dtype=np.float64))
    pred = p.argmax(axis=1)
    return {"joints": int(len(y)), "accuracy": float(np.mean(pred == y)),
            "decisive": float(np.mean(np.abs(p[:, 1] - p[:, 0]) >= margin)),
            "correct_and_decisive": float(np.mean((pred == y) & (np.abs(p[:, 1] - p[:, 0]) >= margin)))}


# ----------------------------------------------------------------------------- weights file
def save_weights(path, grounding: GroundingConfig, actuation: ActuationConfig, *, training: dict) -> Path:
    """Write the versioned weights file."""
    path = Path(path)
    doc = {
        "format": "artlang_warp.weights",
        "version": WEIGHTS_VERSION,
        "grounding": {"lambda_sem": grounding.lambda_sem, "lambda_sp": grounding.lambda_sp,
                      "lambda_act": grounding.lambda_act, "lambda_rel": grounding.lambda_rel,
                      "g_r": list(grounding.g_r), "b_null": grounding.b_null, "w_ent": grounding.w_ent,
                      "w_conf": grounding.w_conf, "gamma": grounding.gamma},
        "actuation": {"endpoint_weights": list(actuation.endpoint_weights)},
        "weight_names": list(WEIGHT_NAMES),
        "training": training,
    }
    path.write_text(json.dumps(doc, indent=2, sort_keys=False) + "\n", encoding="utf-8")
    return path


def load_weights(path=None) -> dict:
    """The weights document; raises ValueError for another format or version."""
    path = Path(path) if path is not None else WEIGHTS_PATH
    doc = json.loads(path.read_text(encoding="utf-8"))
    if doc.get("format") != "artlang_warp.weights" or doc.get("version") != WEIGHTS_VERSION:
        raise ValueError(f"{path}: not a version-{WEIGHTS_VERSION} artlang_warp weights file")
    return doc


def load_trained_config(path=None, base: GroundingConfig = SEED_GROUNDING) -> GroundingConfig:
    """The learned grounding weights (and calibrated γ) as a ``GroundingConfig``."""
    gw = load_weights(path)["grounding"]
    return replace(base, lambda_sem=float(gw["lambda_sem"]), lambda_sp=float(gw["lambda_sp"]),
                   lambda_act=float(gw["lambda_act"]), lambda_rel=float(gw["lambda_rel"]),
                   g_r=tuple(float(x) for x in gw["g_r"]), b_null=float(gw["b_null"]),
                   w_ent=float(gw["w_ent"]), w_conf=float(gw["w_conf"]), gamma=float(gw["gamma"]))


def load_trained_actuation(path=None, base: ActuationConfig = SEED_ACTUATION) -> ActuationConfig:
    """The learned endpoint-classifier weights as an ``ActuationConfig``."""
    aw = load_weights(path)["actuation"]
    return replace(base, endpoint_weights=tuple(float(x) for x in aw["endpoint_weights"]))


def trained_grounding(w: np.ndarray, gamma: float) -> GroundingConfig:
    return config_from_weights(w, DEFAULT_GROUNDING, gamma=float(gamma))
