"""The game solved as a Hamilton-Jacobi-Isaacs PDE: an independent value, its convergence and its optimal controls.

The minimum capture time ``T(q)`` of Eq. (1) (pursuer's wheels in ``[-Vp, Vp]^2`` minimizing,
evader's velocity in the disc ``|w| <= V`` maximizing, target the capture disc ``|q| <= l``)
is the first time the backward reachable tube of the disc covers ``q``. The tube is computed
on ``hj_reachability``'s grid (WENO5 one-sided derivatives, TVD-RK3 in time), a level-set library independent
of this project's synthesis: only Eq. (1) is shared, taken from ``derivations.model.affine_form``
(:mod:`._hji_worker`). The numerical Hamiltonian (:attr:`GridSpec.scheme`) is Godunov's in ``x`` and
Lax-Friedrichs's in ``y`` by default, the library's Lax-Friedrichs in both as the cross-check: Lax-Friedrichs
smears the value's convex kink on the y-axis beyond ``y_c`` into an ``O(h)`` lag of about 3% of V at the default
grids, Godunov's flux does not (:mod:`._hji_worker` gives the measurements).

* Symmetry: Eq. (1) is invariant under ``x -> -x`` (the wheels swapped) and ``y -> -y`` (both
  wheel speeds negated), so the solve runs on the quarter plane with mirror boundary conditions
  on both axes (:meth:`GridSpec.full_plane` gives the whole-plane solve it is checked against).
* First reach: the time is folded in snapshot by snapshot (linear interpolation of the zero
  crossing), so memory holds two value arrays, never the history.
* Convergence: a sequence of grids ``h, h/2, h/4`` (:func:`grid_sequence`); at each state an
  observed order and a Richardson-extrapolated value with a grid-convergence-index error
  (:func:`extrapolate`).
* Controls: the pursuer's bang-bang wheels ``u_i = -Vp sign(sigma_i(q, grad T))`` and the
  evader's direction ``grad T / |grad T|`` (Isaacs' min-max, Eq. (8)), with the switching
  functions from ``derivations.hamiltonian``.

Fields are entries of the one cache (:class:`verify.core.cache.Cache`, namespace ``hji``), keyed by the spec and
the code the solve runs (a lock per field keeps two processes from solving it twice).
"""
from __future__ import annotations

import io
import json
import math
import os
import subprocess
import sys
import tempfile
from dataclasses import asdict, dataclass
from functools import cached_property, lru_cache
from pathlib import Path
from typing import Sequence

import numpy as np
import sympy as sp

from verify.core.cache import Cache, child_env
from verify.paper.params import GameParameters
from derivations.hamiltonian import isaacs
from derivations.symbols import Vx, Vy, b, x, y
from verify.paper.game.surfaces import SingularSurfaces

__all__ = ["GridSpec", "CaptureTimeField", "HJIPursuer", "Extrapolated", "grid_sequence", "solve_field", "solve_fields",
           "solve_sequence", "solve_sequences", "extrapolate", "group_extrapolation", "richardson", "gci_difference", "reference_domain", "reference_depth",
           "paper_cases",
           "DEPTHS", "COARSER", "SCHEMES",
           "MAX_TRUSTED_ORDER"]

_ROOT = Path(__file__).resolve().parents[3]
#: the one cache (namespace ``hji``); ``VERIFY_CACHE`` moves it
CACHE = Cache()

#: the numerical Hamiltonians (:attr:`GridSpec.scheme`): the reference first
SCHEMES = ("godunov", "lax-friedrichs")

#: grid spacings (in units of ``l``) of each run depth: each sequence halves twice
DEPTHS = {"quick": (0.2, 0.1, 0.05), "default": (0.1, 0.05, 0.025), "thorough": (0.05, 0.025, 0.0125)}

#: one grid level coarser than a run depth (``quick`` has none coarser)
COARSER = {"quick": "quick", "default": "quick", "thorough": "default"}


def reference_depth(params: GameParameters, speed: float, depth: str) -> str:
    """The grid depth used at ``speed`` in a run of ``depth``: the run's own at ``Ve_max``, where the synthesis fails and
    the gap must be resolved, one level coarser at any other speed (the 90 s budget of issue 10: at the paper's
    ``Ve = 0.3`` the coarse grids already resolve every family to 2%, and the finest default grid there costs 50 s)."""
    if depth not in DEPTHS:
        raise ValueError(f"depth: one of {sorted(DEPTHS)}, got {depth!r}")
    return depth if math.isclose(speed, params.Ve_max) else COARSER[depth]


def paper_cases(p: GameParameters, depth: str) -> list[tuple[GameParameters, float, str]]:
    """value-hji's HJI cases at the run's parameters: ``(params, speed, grid depth)`` for ``Ve_max`` at the run's
    depth and ``Ve`` one level coarser (:func:`reference_depth`); value-hji-corrected and value-solution read the
    same fields (from the cache)."""
    return [(p, speed, reference_depth(p, speed, depth)) for speed in (p.Ve_max, p.Ve)]


def reference_domain(params: GameParameters, speed: float) -> tuple[float, float, float, float, float]:
    """``(x_max, y_max, x_states, y_states, horizon)`` of the quarter-plane solve for one speed.

    The states checked lie in ``[0, 3 l] x [0, min(max(3 l, 1.5 y_c), 6 l)]`` (so that the US is covered along
    the y-axis where it starts within ``4 l``); the domain adds a margin of ``l`` (the evader flees
    outward while the pursuer turns); the horizon is 25% beyond the US value at the top of
    the state box, ``(y_s - l)/(Vp - V)``. A state not reached within the horizon gets no value.
    """
    l, Vp = params.l, params.Vp_max
    y_c = SingularSurfaces.from_params(params, speed).y_c   # Lemma 5 at this speed: sizes the box, nothing else
    # the US is covered up to 1.5 y_c, but the box stays below 6 l (a slow evader puts y_c far out: Ve = 0.01 Vp gives
    # y_c = 100 l, a grid of 10^7 nodes; the US then lies outside the box and is not checked)
    x_s, y_s = 3.0 * l, min(max(3.0 * l, 1.5 * y_c), 6.0 * l)
    horizon = 1.25 * (y_s - l) / (Vp - speed)
    return x_s + l, y_s + l, x_s, y_s, horizon


@dataclass(frozen=True)
class GridSpec:
    """One level-set solve: the game's numbers, the grid spacing ``h``, the domain and the horizon (all floats).

    ``domain`` is ``"quarter"`` (``[0, x_max] x [0, y_max]``, mirror boundaries on both axes) or
    ``"full"`` (``[-x_max, x_max] x [-y_max, y_max]``, extrapolation at every edge). ``scheme`` is one of
    :data:`SCHEMES`: ``"godunov"`` (Godunov's flux in ``x``, Lax-Friedrichs in ``y``; the reference) or
    ``"lax-friedrichs"`` (the library's own step; the cross-check). ``x64``: the solve in float64 (the reference's
    default) or float32 (the library's default, the cross-check's). Float32's rounding, accumulated over the many
    steps a narrow robot's CFL number needs, biases ``T`` by up to about ``4e-4`` (measured at edge set p14,
    ``b = 0.11 l``: the three quick grids then moved away from the proven bracket together, their error bars
    narrower than the bias); float64 costs about 1.5 times the time.
    """

    l: float
    b: float
    Vp: float
    speed: float
    h: float
    x_max: float
    y_max: float
    horizon: float
    snapshot: float
    domain: str = "quarter"
    accuracy: str = "very_high"
    scheme: str = "godunov"
    x64: bool = True

    def __post_init__(self):
        if self.scheme not in SCHEMES:
            raise ValueError(f"scheme: one of {SCHEMES}, got {self.scheme!r}")
        if self.domain not in ("quarter", "full"):
            raise ValueError(f"domain: 'quarter' or 'full', got {self.domain!r}")

    @classmethod
    def for_params(cls, params: GameParameters, speed: float, h: float, domain: str = "quarter",
                   horizon: float | None = None, scheme: str = "godunov") -> "GridSpec":
        """The reference solve of :func:`reference_domain` at spacing ``h`` (units of ``l``) with ``scheme``."""
        if not 0 < speed < params.Vp_max:
            raise ValueError(f"speed: must satisfy 0 < speed < Vp_max = {params.Vp_max}, got {speed}")
        if not h > 0:
            raise ValueError(f"h: the grid spacing must be > 0, got {h}")
        xm, ym, _, _, hor = reference_domain(params, speed)
        hh = h * params.l
        return cls(params.l, params.b, params.Vp_max, float(speed), hh, xm, ym,
                   float(horizon if horizon is not None else hor), hh / params.Vp_max, domain, scheme=scheme,
                   x64=scheme == "godunov")

    def full_plane(self) -> "GridSpec":
        """The same solve on the whole plane (the check of the mirror boundary conditions)."""
        return GridSpec(**{**asdict(self), "domain": "full"})

    def widened(self, margin: float) -> "GridSpec":
        """The same solve with the far edges moved out by ``margin`` (a multiple of ``h``: the nodes stay where they
        are), the check that the domain's own margin beyond the compared states is enough."""
        steps = margin / self.h
        if not (margin > 0 and math.isclose(steps, round(steps), rel_tol=0, abs_tol=1e-9)):
            raise ValueError(f"margin: a positive multiple of h = {self.h:g}, got {margin!r}")
        return GridSpec(**{**asdict(self), "x_max": self.x_max + margin, "y_max": self.y_max + margin})

    @property
    def shape(self) -> tuple[int, int]:
        """Nodes of the quarter (or of the whole plane)."""
        nx, ny = int(round(self.x_max / self.h)) + 1, int(round(self.y_max / self.h)) + 1
        return (nx, ny) if self.domain == "quarter" else (2 * nx - 1, 2 * ny - 1)

    def key(self) -> str:
        """The field's key in the one cache (:class:`verify.core.cache.Cache`, namespace ``hji``): the spec, the code
        the solve runs (the worker module and everything it imports) and the level-set library's version."""
        return CACHE.key("hji", asdict(self), code=("verify.paper.game._hji_worker",),
                         packages=("numpy", "jax", "hj_reachability"))


@lru_cache(maxsize=None)
def _switching_functions():
    """``sigma1, sigma2`` of ``derivations.hamiltonian`` as NumPy functions of ``(x, y, Vx, Vy, b)``."""

    I = isaacs()
    return sp.lambdify((x, y, Vx, Vy, b), I.sigma1, "numpy"), sp.lambdify((x, y, Vx, Vy, b), I.sigma2, "numpy")


@dataclass(frozen=True)
class CaptureTimeField:
    """The first-reach time ``T`` on the grid of ``spec``: ``T`` has shape ``(len(x), len(y))``, ``inf`` where the
    tube did not reach the node within the horizon; ``seconds`` is the solve's wall time."""

    spec: GridSpec
    x: np.ndarray
    y: np.ndarray
    T: np.ndarray
    seconds: float

    def _fold(self, x, y):
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        if self.spec.domain == "quarter":
            return np.abs(x), np.abs(y), np.sign(x), np.sign(y)
        return x, y, np.ones_like(x), np.ones_like(y)

    def _interp(self, A: np.ndarray, X, Y) -> np.ndarray:
        """Bilinear interpolation of the node array ``A`` at folded states; ``nan`` outside the domain, ``inf`` where a
        corner with positive weight is not finite."""
        fx = (X - self.x[0]) / self.spec.h
        fy = (Y - self.y[0]) / self.spec.h
        # a state on a node up to the coordinates' rounding is that node: a weight of 1e-15 on an unreached neighbour
        # must not make it unreached (the whole plane's nodes -x_max + k h and the quarter's k h differ in the last bit)
        fx, fy = (np.where(np.abs(f - np.rint(f)) < 1e-9, np.rint(f), f) for f in (fx, fy))
        inside = (fx >= 0) & (fy >= 0) & (fx <= len(self.x) - 1) & (fy <= len(self.y) - 1)
        i = np.clip(np.floor(fx).astype(int), 0, len(self.x) - 2)
        j = np.clip(np.floor(fy).astype(int), 0, len(self.y) - 2)
        a, c = fx - i, fy - j
        corners = (A[i, j], A[i + 1, j], A[i, j + 1], A[i + 1, j + 1])
        w = ((1 - a) * (1 - c), a * (1 - c), (1 - a) * c, a * c)
        with np.errstate(invalid="ignore"):
            out = sum(np.where(wk > 0, wk * ck, 0.0) for wk, ck in zip(w, corners))
        known = np.all([np.isfinite(ck) | (wk == 0) for wk, ck in zip(w, corners)], axis=0)
        return np.where(inside, np.where(known, out, np.inf), np.nan)

    def far_edge_first_reach(self) -> float:
        """The earliest capture time on the far edges of the domain (all four for the whole plane, the two away from
        the mirror axes for the quarter; ``inf``: the tube never reaches one). From then on the edges' extrapolation
        feeds into the solve."""
        T = self.T
        edges = [T[-1, :], T[:, -1]] + ([T[0, :], T[:, 0]] if self.spec.domain == "full" else [])
        e = np.concatenate(edges)
        e = e[np.isfinite(e)]
        return float(e.min()) if e.size else math.inf

    def value(self, x, y) -> np.ndarray:
        """Bilinear interpolation of ``T`` at states of any shape; ``nan`` outside the domain, ``inf`` not reached."""
        X, Y, _, _ = self._fold(x, y)
        return self._interp(self.T, X, Y)

    @cached_property
    def _gradient(self):
        T = self.T
        if self.spec.domain == "quarter":
            # central differences across the symmetry axes too (the one-sided ones of np.gradient would be biased)
            T = np.concatenate([T[1:2], T], axis=0)
            T = np.concatenate([T[:, 1:2], T], axis=1)
        with np.errstate(invalid="ignore"):
            gx, gy = np.gradient(T, self.spec.h, self.spec.h)
        if self.spec.domain == "quarter":
            gx, gy = gx[1:, 1:], gy[1:, 1:]
        return np.where(np.isfinite(gx), gx, np.nan), np.where(np.isfinite(gy), gy, np.nan)

    def gradient(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """``grad T`` at states (central differences on the grid, then bilinear; mirrored by the symmetries); ``nan``
        where a neighbouring node was not reached."""
        X, Y, sx, sy = self._fold(x, y)
        out = []
        for g, sgn in zip(self._gradient, (sx, sy)):
            v = self._interp(np.where(np.isfinite(g), g, np.inf), X, Y)
            out.append(np.where(np.isfinite(v), v, np.nan) * np.where(sgn < 0, -1.0, 1.0))
        return out[0], out[1]

    def switching_functions(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """``sigma_1, sigma_2`` of ``derivations.hamiltonian`` at states ``(x, y)`` with ``grad T`` from the field."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        Vx, Vy = self.gradient(x, y)
        s1, s2 = _switching_functions()
        return s1(x, y, Vx, Vy, self.spec.b), s2(x, y, Vx, Vy, self.spec.b)

    def pursuer_controls(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """``u_i = -Vp sign(sigma_i(q, grad T))``: the pursuer's minimizing wheels read from the field (Eq. (8))."""
        s1, s2 = self.switching_functions(x, y)
        Vp = self.spec.Vp
        return -Vp * np.sign(s1), -Vp * np.sign(s2)

    def evader_direction(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """``(sin v2, cos v2) = grad T / |grad T|`` (Eq. (8)) from the field."""
        Vx, Vy = self.gradient(x, y)
        n = np.hypot(Vx, Vy)
        with np.errstate(invalid="ignore", divide="ignore"):
            return Vx / n, Vy / n


@dataclass(frozen=True)
class HJIPursuer:
    """The pursuer strategy read from a field: :meth:`CaptureTimeField.pursuer_controls`, and ``fallback``'s controls
    where the field gives none (states the tube did not reach within the horizon, or a zero switching function)."""

    field: CaptureTimeField
    fallback: object

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` at states ``(x, y)``."""
        u1, u2 = self.field.pursuer_controls(x, y)
        b1, b2 = self.fallback.controls(x, y)
        ok = np.isfinite(u1) & np.isfinite(u2) & (u1 != 0) & (u2 != 0)
        return np.where(ok, u1, b1), np.where(ok, u2, b2)

    def name(self) -> str:
        """``HJI pursuer`` with the grid."""
        return f"HJI-gradient pursuer (h = {self.field.spec.h:g}, else {self.fallback.name()})"


def _run_worker(jobs: list[tuple[GridSpec, Path]], progress: bool) -> None:
    """Solve ``jobs`` in one fresh interpreter (one JAX start-up for all of them)."""
    with tempfile.TemporaryDirectory(prefix="hji-") as tmp:
        spec_path = Path(tmp) / "jobs.json"
        spec_path.write_text(json.dumps([{"spec": {**asdict(s), "progress": progress}, "out": str(o)} for s, o in jobs]))
        env = child_env(os.environ)   # the solver's derivations follow the run's cache (off under --no-cache)
        env["PYTHONPATH"] = os.pathsep.join([str(_ROOT)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
        env.setdefault("JAX_PLATFORMS", "cpu")
        proc = subprocess.run([sys.executable, "-m", "verify.paper.game._hji_worker", str(spec_path)],
                              cwd=_ROOT, env=env, stdout=subprocess.PIPE, stderr=None if progress else subprocess.PIPE,
                              text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"the level-set solve failed (exit {proc.returncode}): {(proc.stderr or '')[-2000:]}")


def solve_fields(specs: Sequence[GridSpec], progress: bool = True, cache: bool = True) -> list[CaptureTimeField]:
    """The fields of ``specs``, from the cache or solved together in one fresh interpreter (JAX never enters this
    process). A lock per field keeps two processes from solving the same one. ``VERIFY_PROGRESS=0`` in the
    environment turns the solver's progress bars off (the atlas's workers set it: their bars would interleave)."""
    progress = progress and os.environ.get("VERIFY_PROGRESS", "1") != "0"
    keys = [s.key() for s in specs]
    with CACHE.lock("hji", keys):
        found = {k: CACHE.get_npz("hji", k) for k in dict.fromkeys(keys)} if cache else {}
        todo = {k: s for s, k in zip(specs, keys) if found.get(k) is None}
        if todo:
            with tempfile.TemporaryDirectory(prefix="hji-out-") as tmp:
                outs = {k: Path(tmp) / f"{k}.npz" for k in todo}
                _run_worker([(s, outs[k]) for k, s in todo.items()], progress)
                for k, path in outs.items():
                    data = path.read_bytes()
                    CACHE.put_bytes("hji", k, data, ".npz")
                    with np.load(io.BytesIO(data)) as z:
                        found[k] = {n: z[n] for n in z.files}
        return [CaptureTimeField(s, found[k]["x"], found[k]["y"], found[k]["T"], float(found[k]["seconds"]))
                for s, k in zip(specs, keys)]


def solve_field(spec: GridSpec, progress: bool = True, cache: bool = True) -> CaptureTimeField:
    """One field (see :func:`solve_fields`)."""
    return solve_fields([spec], progress=progress, cache=cache)[0]


def grid_sequence(params: GameParameters, speed: float, depth: str = "default",
                  scheme: str = "godunov") -> list[GridSpec]:
    """The three nested grids of a run depth (``quick``, ``default``, ``thorough``) with ``scheme``, coarsest first."""
    if depth not in DEPTHS:
        raise ValueError(f"depth: one of {sorted(DEPTHS)}, got {depth!r}")
    return [GridSpec.for_params(params, speed, h, scheme=scheme) for h in DEPTHS[depth]]


def solve_sequence(params: GameParameters, speed: float, depth: str = "default",
                   progress: bool = True) -> list[CaptureTimeField]:
    """Solve (or load) the grid sequence of ``depth``, coarsest first."""
    return solve_fields(grid_sequence(params, speed, depth), progress=progress)


def solve_sequences(params: GameParameters, speeds: Sequence[float], depth: str = "default",
                    progress: bool = True) -> list[list[CaptureTimeField]]:
    """:func:`solve_sequence` at each of ``speeds``, each at its :func:`reference_depth` for a run of ``depth``, solved
    together (one JAX start-up for all): one list of fields per speed, coarsest first."""
    seqs = [grid_sequence(params, v, reference_depth(params, v, depth)) for v in speeds]
    solved = solve_fields([s for seq in seqs for s in seq], progress=progress)
    out, k = [], 0
    for seq in seqs:
        out.append(solved[k:k + len(seq)])
        k += len(seq)
    return out


@dataclass(frozen=True)
class Extrapolated:
    """Per state (each of the states' shape): the finest value, the observed order, the extrapolated value and its
    error estimate, and whether the three grids converge monotonically (the asymptotic range).

    ``error`` is the grid convergence index ``Fs d / (2^p - 1)`` with ``Fs = 1.25`` (Roache) where the convergence
    is monotone with ``p`` in ``[0.5, 4]``, ``p`` capped at :data:`MAX_TRUSTED_ORDER` for the value and the error
    (``order`` is the observed one), and ``d = max(|T_2 - T_3|, |T_1 - T_2| / 2^p)`` (:func:`gci_difference`);
    elsewhere the finest value is kept and ``error = 3 max(|T_1 - T_2|, |T_2 - T_3|)``.
    """

    values: np.ndarray      # (3, ...) coarsest first
    finest: np.ndarray
    order: np.ndarray
    value: np.ndarray
    error: np.ndarray
    monotone: np.ndarray

    @property
    def reached(self) -> np.ndarray:
        """All three grids reached the state within the horizon."""
        return np.all(np.isfinite(self.values), axis=0)


#: the highest convergence order an error bar may assume. The value is Lipschitz but not C^1 across the singular
#: surfaces (US, TS, DS, the tributaries), where level-set schemes converge at first order at best; a higher order
#: observed on three grids is pre-asymptotic (at edge parameters p11 the quick grids showed p ~ 2.5 and a false
#: 3-error-bar "disagreement" in Region II that the default grids, at p ~ 0.5, dissolve), so it is not trusted.
MAX_TRUSTED_ORDER = 1.0


def gci_difference(d1: np.ndarray, d2: np.ndarray, order) -> np.ndarray:
    """The difference a GCI error bar scales: ``max(|d2|, |d1| / 2^p)`` for the coarse and fine differences
    ``d1 = T_1 - T_2``, ``d2 = T_2 - T_3`` at the trusted order ``p``. At order ``p`` the fine difference is the coarse
    one over ``2^p``; a fine difference much smaller than that is a near-crossing of the grids' errors, not
    convergence (measured: at the quick grids a Region II state had ``d1/d2 = 16``, and the bar from ``d2`` alone put
    the closed-form value 3.8 bars away; the default grids put it 0.4 bars away), so it may not shrink the bar."""
    return np.maximum(np.abs(d2), np.abs(d1) / 2.0 ** order)


def richardson(values: np.ndarray, order: float) -> tuple[np.ndarray, np.ndarray]:
    """Extrapolated value and GCI error ``1.25 d / (2^p - 1)`` (``d``: :func:`gci_difference`) of three grids
    (``values`` shape ``(3, ...)``) at one given order ``p`` (for example a family's median observed order: pointwise
    orders are noisy), capped at :data:`MAX_TRUSTED_ORDER`."""
    d1, d2 = values[0] - values[1], values[1] - values[2]
    p = min(float(order), MAX_TRUSTED_ORDER)
    denom = 2.0 ** p - 1.0
    return values[2] - d2 / denom, 1.25 * gci_difference(d1, d2, p) / denom


def group_extrapolation(E: Extrapolated, groups: np.ndarray, orders: dict | None = None
                        ) -> tuple[np.ndarray, np.ndarray, dict]:
    """Values and errors with one order per group of states (for example the synthesis families): the median of the
    group's pointwise observed orders, since a pointwise order can be coincidentally high and shrink its own error
    bar; or the given ``orders`` (``{group: p}``, for example measured on a denser set of states). Returns
    ``(value, error, {group: order})``; states outside the asymptotic range keep :func:`extrapolate`'s."""
    value, err = E.value.copy(), E.error.copy()
    used = {}
    for g in np.unique(groups):
        m = (groups == g) & E.reached
        if orders is not None:
            if int(g) not in orders:
                continue
            p_g = orders[int(g)]
        elif np.isfinite(E.order[m]).any():
            p_g = float(np.nanmedian(E.order[m]))
        else:
            continue
        used[int(g)] = p_g
        mm = m & E.monotone
        value[mm], err[mm] = richardson(E.values[:, mm], p_g)
    return value, err, used


def extrapolate(fields: Sequence[CaptureTimeField], x, y) -> Extrapolated:
    """Richardson extrapolation of three nested grids (spacing ratio 2) at states ``(x, y)``."""
    if len(fields) != 3:
        raise ValueError(f"extrapolation needs three grids, got {len(fields)}")
    hs = [f.spec.h for f in fields]
    if not all(math.isclose(hs[k], 2 * hs[k + 1], rel_tol=1e-12) for k in range(2)):
        raise ValueError(f"the grids must halve: spacings {hs}")
    T = np.stack([f.value(x, y) for f in fields])
    with np.errstate(invalid="ignore", divide="ignore"):  # unreached states are inf on some grid: nan, then masked
        d1, d2 = T[0] - T[1], T[1] - T[2]
        ratio = d1 / d2
        p = np.log2(ratio)
        mono = np.isfinite(p) & (d1 * d2 > 0) & (p >= 0.5) & (p <= 4.0)
        trusted = np.where(mono, np.minimum(p, MAX_TRUSTED_ORDER), 1.0)
        denom = 2.0 ** trusted - 1.0
        value = np.where(mono, T[2] - d2 / denom, T[2])
        error = np.where(mono, 1.25 * gci_difference(d1, d2, trusted) / denom,
                         3.0 * np.maximum(np.abs(d1), np.abs(d2)))
    ok = np.all(np.isfinite(T), axis=0)
    nan = np.full(T[2].shape, np.nan)
    return Extrapolated(T, T[2], np.where(mono & ok, p, np.nan), np.where(ok, value, nan), np.where(ok, error, nan),
                        mono & ok)
