"""Lemma 2 (Sec. 5, Fig. 6): a periodic orbit of ``Pi_P(Ve(t))`` against an evader switching between two speeds.

The play of the proof of Lemma 2, from a start ``q`` in ``R_S' - R_S`` (straight in ``P(Ve)``, rotate in
``P(Ve_max)``):

* phase A, ``t_A`` long: the evader runs at ``Ve_max`` playing ``Gamma_P(Ve_max)``; ``Pi_P(Ve(t))`` uses
  ``P(Ve_max)``, where ``q`` rotates, so the pursuer turns in place (arc ``C2`` of Fig. 6) to ``q2``;
* phase B, ``t_B`` long: the evader slows to ``Ve`` playing ``Gamma_P(Ve)``; ``Pi_P(Ve(t))`` now uses
  ``P(Ve)``, where ``q2`` goes straight, and the state runs along the straight characteristic of
  ``P(Ve)`` through ``q2`` (arc ``C1``) back to ``q``;

and again, forever. In ``P(Ve)``'s Region I the matched play moves the state on a straight line (the
characteristic), so a two-arc cycle from ``q`` exists exactly when the rotating orbit of phase A
re-crosses the characteristic of ``P(Ve)`` through ``q`` while still rotating and at a point of ``R_S'``
(:func:`cycle_guess`). The crossing gives the initial ``(t_A, t_B)``; :func:`find_cycle` then solves
``return_map(q; t_A, t_B) = q`` (two equations, two unknowns) on the exact event-driven simulator
(:mod:`verify.paper.game.play`) and checks the recorded period against both partitions.

Method: ``scipy.optimize.root`` (MINPACK ``hybr``) with the simulator as the map. A CasADi
boundary-value problem was not used: the closed loop is a switched feedback of two partitions and
of the synthesis' evader direction (a numerical inverse of the characteristics, not a symbolic
expression), which a collocation model would have to approximate; the simulator evaluates the
return map exactly (closed-form arcs, events bisected to ulps), the unknowns are only the two phase
durations, and the map is smooth in them while the arcs keep their regions, so a 2x2 root on it is
both cheaper and more accurate (residuals at rounding level).

The Floquet multipliers are the eigenvalues of the return map's Jacobian in ``q`` at fixed
``(t_A, t_B)`` (central differences); all of modulus below one means the cycle attracts nearby states.
For the paper's parameters every two-arc cycle found is a saddle (one real multiplier above one): a
fixed-time schedule follows it only while the rounding errors, growing geometrically, stay small.

For the paper's parameters the two-arc cycles start in a small part of ``R_S' - R_S`` next to the lower
end of the barrier of ``P(Ve_max)``; from the paper's ``q1`` the rotating orbit re-crosses the
characteristic just beyond the TS of ``P(Ve)``, and the return map closes on an orbit with a third, short
arc (the pursuer rotates at ``Ve`` before going straight): ``find_cycle(..., strict=False)``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
from scipy.optimize import root

from verify.paper.params import GameParameters
from verify.paper.game.partition import Partition, Region
from verify.paper.game.play import Match, Trajectory, simulate, simulate_matches
from verify.paper.game.strategies import ConstantSpeed, EvaderStrategy, InstantaneousPartitionStrategy, PartitionStrategy, SwitchingSpeed
from verify.paper.game.crosscheck import TOLERANCE_REASON, reference_play

__all__ = ["CycleError", "CycleSchedule", "CycleStart", "Cycle", "check_start", "return_map", "cycle_guess",
           "cycle_starts", "find_cycle", "search_cycle", "search_cycle_cached", "play_cycle", "play_cycles", "period_states"]


class CycleError(ValueError):
    """No Lemma 2 cycle from this start; ``kind`` says why.

    ``"input"`` (the hypotheses fail: the barrier closes, ``q`` not in ``R_S' - R_S``),
    ``"no-crossing"`` (the rotating orbit never re-crosses the characteristic through ``q`` inside ``R_S'``),
    ``"not-converged"`` (the root solve failed), ``"leaves-region"`` (the closed orbit leaves the regions the
    argument needs, or is captured).
    """

    def __init__(self, kind: str, message: str):
        super().__init__(message)
        self.kind = kind


@dataclass(frozen=True)
class CycleSchedule(SwitchingSpeed):
    """``Ve_max`` on ``[0, t_A)``, ``Ve`` on ``[t_A, t_A + t_B)``, repeated: a periodic :class:`SwitchingSpeed`.

    The local phase ``t mod period`` is snapped to the schedule's edges within a few ulps, so that a period
    boundary reached as a sum of segment lengths reads as the edge itself (the speed after it), not as a
    point a few ulps before it (which :meth:`SwitchingSpeed.next_change` would answer with a segment of a
    few ulps).
    """

    @classmethod
    def of(cls, params: GameParameters, t_A: float, t_B: float) -> "CycleSchedule":
        """The schedule of Lemma 2's evader for phase durations ``t_A`` (at ``Ve_max``) and ``t_B`` (at ``Ve``)."""
        return cls((float(t_A),), (params.Ve_max, params.Ve), period=float(t_A) + float(t_B))

    def _local(self, t):
        t = np.asarray(t, float)
        P = self.period
        k = np.floor(t / P)
        u = t - k * P
        tol = 16 * np.spacing(np.maximum(np.abs(t), P))
        wrap = u >= P - tol
        k = np.where(wrap, k + 1, k)
        u = np.where(wrap, 0.0, np.maximum(u, 0.0))
        for e in self.times:
            u = np.where(np.abs(u - e) <= tol, e, u)
        return u, k * P


@dataclass
class _Loop:
    """The players of Lemma 2 for one parameter set (the syntheses are built once and shared)."""

    params: GameParameters

    def __post_init__(self) -> None:
        p = self.params
        self.A, self.B = Partition.from_params(p, p.Ve_max), Partition.from_params(p, p.Ve)
        self.pursuer = InstantaneousPartitionStrategy(p)
        self.fixed = PartitionStrategy(p, p.Ve_max)
        self.evader = EvaderStrategy(p, None, ConstantSpeed(p.Ve_max))

    def with_schedule(self, schedule) -> EvaderStrategy:
        """The evader ``Gamma_P(Ve(t))`` with ``schedule`` (the shared object, its schedule replaced)."""
        self.evader.schedule = schedule
        return self.evader

    def straight_velocity(self, x, y) -> np.ndarray:
        """Reduced velocity of phase B (``P(Ve)``'s controls, evader at ``Ve`` along ``Gamma_P(Ve)``), shape ``(2, n)``."""
        p = self.params
        x, y = np.atleast_1d(np.asarray(x, float)), np.atleast_1d(np.asarray(y, float))
        c = self.B.classify(x, y)
        sx, cy = self.with_schedule(ConstantSpeed(p.Ve)).direction(x, y, 0.0)
        nu, om = 0.5 * (c.u1 + c.u2), (c.u2 - c.u1) / (2 * p.b)
        return np.stack([om * y + p.Ve * sx, -om * x - nu + p.Ve * cy])


@lru_cache(maxsize=8)
def _loop(params: GameParameters) -> _Loop:
    return _Loop(params)


def check_start(params: GameParameters, q) -> tuple[float, float]:
    """Lemma 2's hypotheses at ``q``: the barrier does not close, ``q`` is in ``R_S' - R_S``.

    That is, in Region I of ``P(Ve)`` (straight; the US is left out) and not in ``R_S`` of ``P(Ve_max)``.

    Returns ``q`` as floats; raises :class:`CycleError` (``kind="input"``) with the reason otherwise.
    """
    if params.barrier_closes:
        raise CycleError("input", f"the barrier closes for these parameters (rho_v = {params.rho_v:.6g} >= tan(S)/rho_d): "
                                  "the syntheses of Lemma 2's strategies assume capture from everywhere")
    x, y = (float(v) for v in q)
    if not (math.isfinite(x) and math.isfinite(y)):
        raise CycleError("input", f"q = {q!r}: not a finite state")
    L = _loop(params)
    a, c = L.A.classify(x, y), L.B.classify(x, y)
    if int(a.region) == Region.CAPTURED:
        raise CycleError("input", f"q = ({x:.6g}, {y:.6g}) lies in the capture disc")
    if bool(a.straight):
        raise CycleError("input", f"q = ({x:.6g}, {y:.6g}) lies in R_S of P(Ve_max): Pi_P(Ve_max) already goes straight "
                                  "there, Lemma 2 needs a start in R_S' - R_S")
    if not bool(c.straight) or int(c.region) != Region.REGION_I:
        raise CycleError("input", f"q = ({x:.6g}, {y:.6g}) is not in Region I of P(Ve) (R_S' off the US): Lemma 2 needs a "
                                  "start in R_S' - R_S")
    return x, y


def return_map(params: GameParameters, q, t_A: float, t_B: float, starts=None, **kw):
    """States after one period ``t_A + t_B`` of Lemma 2's play, from ``starts`` (default ``[q]``), shape ``(2, n)``.

    The pursuer plays ``Pi_P(Ve(t))`` and the evader ``Gamma_P(Ve(t))`` with :class:`CycleSchedule`;
    ``kw`` goes to :func:`~verify.paper.game.play.simulate`. Also returns the :class:`~verify.paper.game.play.Play`.
    """
    L = _loop(params)
    starts = np.reshape(np.asarray(q if starts is None else starts, float), (2, -1))
    xs, ys = starts[0], starts[1]
    ev = L.with_schedule(CycleSchedule.of(params, t_A, t_B))
    kw.setdefault("max_events", 200)
    play = simulate(params, L.pursuer, ev, xs, ys, t_max=float(t_A) + float(t_B), **kw)
    return np.stack([play.x_end, play.y_end]), play


@dataclass(frozen=True)
class CycleStart:
    """The crossing test of one start ``q`` (see :func:`cycle_guess`).

    ``admits`` is True when the rotating orbit re-crosses the characteristic of ``P(Ve)`` through ``q``
    inside ``R_S'``; then ``t_A``, ``t_B`` are the phase durations it gives, ``q2`` the crossing and
    ``margin`` the smallest of three time slacks (how much longer phase A could rotate, how much earlier
    on the characteristic phase B could start in ``R_S'``, how long after ``q`` the characteristic stays out
    of ``R_S``). ``reason`` says why not otherwise.
    """

    q: tuple[float, float]
    admits: bool
    t_A: float = math.nan
    t_B: float = math.nan
    q2: tuple[float, float] = (math.nan, math.nan)
    margin: float = math.nan
    reason: str = ""


def _line_exit(pred, q, v, h_max: float, n: int = 256, iters: int = 60) -> float:
    """The first ``h`` in ``(0, h_max]`` where ``pred(q + h v)`` fails (``h_max`` if never): grid then bisection."""
    h = h_max * np.arange(1, n + 1) / n
    ok = pred(q[0] + h * v[0], q[1] + h * v[1])
    if ok.all():
        return float(h_max)
    k = int(np.argmin(ok))
    lo, hi = (h[k - 1] if k else 0.0), h[k]
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        if pred(np.array([q[0] + mid * v[0]]), np.array([q[1] + mid * v[1]]))[0]:
            lo = mid
        else:
            hi = mid
    return float(lo)


def cycle_starts(params: GameParameters, xs, ys, horizon: float | None = None, samples: int = 200) -> list[CycleStart]:
    """The crossing test of :func:`cycle_guess` for many starts at once (one batch simulation of phase A).

    States not in ``R_S' - R_S`` get ``admits=False`` with the reason. ``horizon`` bounds phase A
    (default: one full turn of the pursuer, ``2 pi b / Vp_max``).
    """
    p = params
    L = _loop(p)
    xs, ys = np.atleast_1d(np.asarray(xs, float)), np.atleast_1d(np.asarray(ys, float))
    out: list[CycleStart | None] = [None] * xs.size
    good = []
    for i, (x, y) in enumerate(zip(xs, ys)):
        try:
            check_start(p, (x, y))
            good.append(i)
        except CycleError as exc:
            out[i] = CycleStart((float(x), float(y)), False, reason=str(exc))
    if good:
        horizon = 2 * math.pi * p.b / p.Vp_max if horizon is None else horizon
        trajs = _phase_a(p, xs[good], ys[good], horizon, samples)
        vB = L.straight_velocity(xs[good], ys[good])
        for j, i in enumerate(good):
            out[i] = _crossing(L, (float(xs[i]), float(ys[i])), trajs[j], vB[:, j])
    return out


def _phase_a(p: GameParameters, xs, ys, horizon: float, samples: int) -> list[Trajectory | None]:
    """Recorded phase-A orbits (``Pi_P(Ve_max)`` against ``Gamma_P(Ve_max)``, the pursuer's play in phase A)."""
    L = _loop(p)
    ev = L.with_schedule(ConstantSpeed(p.Ve_max))
    kw = dict(t_max=horizon, max_events=40, record=True, samples=samples)
    try:
        return list(simulate(p, L.fixed, ev, xs, ys, **kw).trajectories)
    except (ValueError, FloatingPointError):      # one failing game fails the batch: run them one by one
        trajs = []
        for x, y in zip(xs, ys):
            try:
                trajs.append(simulate(p, L.fixed, ev, [x], [y], **kw).trajectories[0])
            except (ValueError, FloatingPointError):
                trajs.append(None)
        return trajs


def _crossing(L: _Loop, q: tuple[float, float], traj: Trajectory | None, vB: np.ndarray) -> CycleStart:
    """The first re-crossing of the phase-A orbit with the characteristic of ``P(Ve)`` through ``q`` (upstream of ``q``)."""
    if traj is None:
        return CycleStart(q, False, reason="the simulator failed on the phase-A orbit")
    a = traj.arrays()
    rot = a["u1"] != a["u2"]
    rot[0] = True
    stop = int(np.argmin(rot)) if not rot.all() else rot.size      # the rotating arc only
    X, Y, T = a["x"][:stop], a["y"][:stop], a["t"][:stop]
    speed2 = float(vB @ vB)
    n = np.array([-vB[1], vB[0]]) / math.sqrt(speed2)
    side = (X - q[0]) * n[0] + (Y - q[1]) * n[1]
    along = -((X - q[0]) * vB[0] + (Y - q[1]) * vB[1]) / speed2       # time on the characteristic from there to q
    k = np.flatnonzero(np.sign(side[2:]) != np.sign(side[1:-1])) + 1
    k = k[along[k + 1] > 0]
    if not k.size:
        return CycleStart(q, False, reason="the rotating orbit of phase A never re-crosses the straight characteristic of "
                                           "P(Ve) through q upstream of q")
    j = int(k[0])
    w = side[j] / (side[j] - side[j + 1])
    tA = float(T[j] + w * (T[j + 1] - T[j]))
    q2 = np.array([X[j] + w * (X[j + 1] - X[j]), Y[j] + w * (Y[j + 1] - Y[j])])
    tB = float(along[j] + w * (along[j + 1] - along[j]))
    if not bool(L.B.classify(*q2).straight):
        return CycleStart(q, False, tA, tB, (float(q2[0]), float(q2[1])),
                          reason="the rotating orbit re-crosses the characteristic through q outside R_S' (beyond the TS "
                                 "of P(Ve)): phase B would start by rotating")
    slack_A = float(T[stop - 1] - tA) if stop < rot.size else float(T[-1] - tA)
    qa = np.asarray(q)
    slack_B = _line_exit(lambda x, y: L.B.classify(x, y).straight, q2, -vB, 4 * tB + 1.0)
    slack_q = _line_exit(lambda x, y: ~L.A.classify(x, y).straight & (np.hypot(x, y) > L.params.l), qa, vB, 4 * tB + 1.0)
    return CycleStart(q, True, tA, tB, (float(q2[0]), float(q2[1])), min(slack_A, slack_B, slack_q))


def cycle_guess(params: GameParameters, q) -> CycleStart:
    """Does ``q`` admit a two-arc Lemma 2 cycle? The crossing test, and the initial ``(t_A, t_B)`` it gives.

    Phase A from ``q`` is simulated (rotating, evader at ``Ve_max``); phase B moves the state on the
    straight characteristic of ``P(Ve)`` through ``q`` with the reduced velocity of Eq. (1). A cycle exists
    iff the rotating arc re-crosses that characteristic upstream of ``q`` at a point of ``R_S'``.
    Raises :class:`CycleError` (``kind="input"``) if ``q`` is not a Lemma 2 start.
    """
    check_start(params, q)
    return cycle_starts(params, [q[0]], [q[1]])[0]


@dataclass(frozen=True)
class Cycle:
    """A closed orbit of Lemma 2's play (see :func:`find_cycle`).

    ``residual`` is ``|return_map(q) - q|``; ``min_distance_over_l`` the smallest ``|x| / l`` on the
    recorded period; ``multipliers`` the eigenvalues of the return map's Jacobian ``jacobian`` in ``q``
    (Floquet multipliers; ``stable`` if all have modulus below one); ``checks`` the region tests along
    the recorded period; ``trajectory`` that period (dense samples).
    """

    params: GameParameters
    q: tuple[float, float]
    t_A: float
    t_B: float
    q2: tuple[float, float]
    residual: float
    min_distance_over_l: float
    jacobian: tuple[tuple[float, float], tuple[float, float]]
    multipliers: tuple[complex, complex]
    checks: dict[str, Any]
    margin: float
    trajectory: Trajectory = field(repr=False, compare=False)

    @property
    def period(self) -> float:
        """``t_A + t_B``."""
        return self.t_A + self.t_B

    @property
    def stable(self) -> bool:
        """All Floquet multipliers inside the unit circle."""
        return max(abs(m) for m in self.multipliers) < 1.0

    def schedule(self) -> CycleSchedule:
        """The evader's speed schedule of this cycle."""
        return CycleSchedule.of(self.params, self.t_A, self.t_B)

    def evidence(self) -> dict[str, Any]:
        """JSON-ready summary."""
        return {"q": list(self.q), "t_A": self.t_A, "t_B": self.t_B, "period": self.period, "q2": list(self.q2),
                "closure_residual": self.residual, "min_distance_over_l": self.min_distance_over_l,
                "return_map_jacobian": [list(r) for r in self.jacobian],
                "floquet_multipliers": [[m.real, m.imag] for m in self.multipliers],
                "floquet_moduli": [abs(m) for m in self.multipliers], "stable": self.stable,
                "margin_time": self.margin, "checks": self.checks}


def _validate(L: _Loop, q, t_A: float, t_B: float, play) -> tuple[dict[str, Any], str]:
    """Region tests along one recorded period: ``(checks, failure message or "")``."""
    p = L.params
    tr = play.trajectories[0]
    a = tr.arrays()
    t, x, y = a["t"], a["x"], a["y"]
    T = t_A + t_B
    eps = 1e-12 * (1 + T)                       # the speed change is found to a few ulps: the control changes there
    inA, inB = t <= t_A + eps, t >= t_A - eps
    ca, cb = L.A.classify(x, y), L.B.classify(x, y)
    u_rot = (a["u1"] != a["u2"])[1:]
    tt = t[1:]
    seg_A, seg_B = tt <= t_A - eps, (tt >= t_A + eps) & (tt <= T - eps)
    switches = [e for e in tr.events if e[1] == "switch" and min(abs(e[0] - t_A), abs(e[0] - T)) > eps]
    r = np.hypot(x, y) / p.l
    checks = {
        "ended_by": str(play.ended_by[0]),
        "phase_A_rotates_in_P(Ve_max)": bool(np.all(~ca.straight[inA])),
        "phase_B_straight_in_P(Ve)": bool(np.all(cb.straight[inB])),
        "controls_rotate_then_straight": bool(np.all(u_rot[seg_A]) and not np.any(u_rot[seg_B])),
        "pursuer_switches_only_at_speed_change": not switches,
        "outside_capture_disc": bool(np.all(r > 1.0)),
        "fraction_in_R_S'-R_S": float(np.mean(cb.straight & ~ca.straight)),
        "samples": int(t.size),
    }
    if checks["ended_by"] != "t_max":
        return checks, f"the period ends by {checks['ended_by']} before t_A + t_B"
    bad = [k for k in ("outside_capture_disc", "phase_A_rotates_in_P(Ve_max)", "phase_B_straight_in_P(Ve)",
                       "controls_rotate_then_straight", "pursuer_switches_only_at_speed_change") if not checks[k]]
    if bad:
        extra = (f" (pursuer control changes at t = {[round(e[0], 9) for e in switches]})" if switches else "")
        return checks, "the closed orbit breaks " + ", ".join(bad) + extra
    return checks, ""


def _jacobian(params: GameParameters, q, t_A: float, t_B: float, h: float) -> np.ndarray:
    """Central differences of the return map in ``q`` at fixed phase durations (one batch of four games)."""
    q = np.asarray(q, float)
    d = np.array([[h, 0.0], [-h, 0.0], [0.0, h], [0.0, -h]])
    ends, _ = return_map(params, q, t_A, t_B, starts=(q + d).T)
    return np.stack([(ends[:, 0] - ends[:, 1]) / (2 * h), (ends[:, 2] - ends[:, 3]) / (2 * h)], axis=1)


def find_cycle(params: GameParameters, q, *, tol: float = 1e-11, samples: int = 400, h: float = 1e-6,
               strict: bool = True) -> Cycle:
    """Lemma 2's closed orbit from ``q`` in ``R_S' - R_S``: solve ``return_map(q; t_A, t_B) = q``.

    The initial ``(t_A, t_B)`` is the crossing of :func:`cycle_guess`; the root is found by
    ``scipy.optimize.root`` (``hybr``) on the exact simulator; the closed orbit is re-simulated with
    ``samples`` points per arc and checked: not captured, phase A rotating in ``P(Ve_max)``, phase B
    straight in ``P(Ve)``, the pursuer's control changing only at the evader's speed change.

    ``strict=False`` also solves from a crossing outside ``R_S'`` and keeps a closed orbit that breaks the
    two-arc structure (the failed tests are then in ``checks``); it must still close and avoid capture.

    Raises
    ------
    CycleError
        ``kind`` ``"input"``, ``"no-crossing"``, ``"not-converged"`` or ``"leaves-region"`` (see there).
    """
    q = np.asarray(check_start(params, q))
    guess = cycle_guess(params, q)
    if not guess.admits and (strict or not math.isfinite(guess.t_A)):
        raise CycleError("no-crossing", f"q = ({q[0]:.6g}, {q[1]:.6g}): {guess.reason}")
    scale = 1.0 + float(np.hypot(*q))

    def F(z):
        if not (z[0] > 0 and z[1] > 0):
            return np.full(2, 1e3)
        ends, _ = return_map(params, q, z[0], z[1])
        return ends[:, 0] - q

    sol = root(F, [guess.t_A, guess.t_B], method="hybr", options={"xtol": 1e-14})
    t_A, t_B = (float(v) for v in sol.x)
    res = float(np.hypot(*F(sol.x)))
    if not (t_A > 0 and t_B > 0 and res <= tol * scale):
        raise CycleError("not-converged", f"q = ({q[0]:.6g}, {q[1]:.6g}): the root solve stopped at t_A = {t_A:.6g}, "
                                          f"t_B = {t_B:.6g} with closure residual {res:.3g} ({sol.message})")
    L = _loop(params)
    _, play = return_map(params, q, t_A, t_B, record=True, samples=samples)
    checks, why = _validate(L, q, t_A, t_B, play)
    checks["two_arc_cycle"] = not why
    if why:
        checks["breaks"] = why
    if why and (strict or checks["ended_by"] != "t_max" or not checks["outside_capture_disc"]):
        raise CycleError("leaves-region", f"q = ({q[0]:.6g}, {q[1]:.6g}), t_A = {t_A:.9g}, t_B = {t_B:.9g} closes (residual "
                                          f"{res:.2g}) but {why}")
    a = play.trajectories[0].arrays()
    k = int(np.argmin(np.abs(a["t"] - t_A)))
    J = _jacobian(params, q, t_A, t_B, h)
    mult = tuple(complex(m) for m in np.linalg.eigvals(J))
    return Cycle(params, (float(q[0]), float(q[1])), t_A, t_B, (float(a["x"][k]), float(a["y"][k])), res,
                 float(np.min(np.hypot(a["x"], a["y"])) / params.l), tuple(tuple(float(v) for v in r) for r in J), mult,
                 checks, guess.margin, play.trajectories[0])


def _candidates(params: GameParameters, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Grid states of quadrant I around the barrier of ``P(Ve_max)`` (where Lemma 2's cycles live), in ``R_S' - R_S``."""
    L = _loop(params)
    S = L.A.surfaces
    (bx, by), (ex, ey) = S.bup, S.barrier_end
    pad = 0.3 * params.l
    gx = np.arange(max(min(bx, ex) - pad, 0.0) + 0.5 * step, max(bx, ex) + pad, step)
    gy = np.arange(max(min(by, ey) - pad, 0.0) + 0.5 * step, max(by, ey) + pad, step)
    X, Y = np.meshgrid(gx, gy)
    X, Y = np.round(X.ravel(), 10), np.round(Y.ravel(), 10)
    a, c = L.A.classify(X, Y), L.B.classify(X, Y)
    keep = ~a.straight & (c.region == Region.REGION_I) & ~a.near_boundary & ~c.near_boundary
    return X[keep], Y[keep]


def search_cycle(params: GameParameters, step: float = 0.02) -> tuple[Cycle | None, dict[str, Any]]:
    """A Lemma 2 witness for ``params``: the paper's ``q1`` if it admits a checked cycle, else the best grid start.

    The grid (spacing ``step * l``) covers ``R_S' - R_S`` around the barrier of ``P(Ve_max)``; starts are
    ranked by the crossing test's time margin and solved in that order until one cycle passes the
    checks. Returns ``(cycle or None, report)``; the report says what was tried (``q1``'s outcome, how
    many grid starts admit a cycle, the failures).
    """
    report: dict[str, Any] = {"q1": {"q": list(params.q1)}}
    try:
        cyc = find_cycle(params, params.q1)
        report["q1"]["result"] = "cycle"
        report["chosen"] = "q1"
        return cyc, report
    except CycleError as exc:
        report["q1"].update(result=exc.kind, reason=str(exc))
    xs, ys = _candidates(params, step * params.l)
    starts = cycle_starts(params, xs, ys)
    ok = sorted((s for s in starts if s.admits), key=lambda s: -s.margin)
    report["grid"] = {"step_over_l": step, "states_in_band": int(xs.size), "admit_two_arc_cycle": len(ok),
                      "best_margins": [s.margin for s in ok[:5]]}
    failures = []
    for s in ok[:10]:
        try:
            cyc = find_cycle(params, s.q)
            report["chosen"] = "grid start of largest margin" + (f" (after {len(failures)} failures)" if failures else "")
            report["failures"] = failures
            return cyc, report
        except CycleError as exc:
            failures.append({"q": list(s.q), "kind": exc.kind, "reason": str(exc)})
    report["failures"] = failures
    report["chosen"] = None
    return None, report


@lru_cache(maxsize=4)
def search_cycle_cached(params: GameParameters, step: float = 0.02) -> tuple[Cycle | None, dict[str, Any]]:
    """:func:`search_cycle`, remembered per ``(params, step)`` (the ``lemma-2`` and ``theorem-2`` checks share it)."""
    return search_cycle(params, step)


def play_cycle(params: GameParameters, cycle: Cycle, periods: float, *, fixed: bool = False, record: bool = True,
               samples: int = 24, max_events: int | None = None):
    """Simulate the cycle's evader behaviour from ``q`` for ``periods`` periods (``t_max = periods * period``).

    ``fixed=False``: against ``Pi_P(Ve(t))`` (the cycle); ``fixed=True``: against ``Pi_P(Ve_max)``
    (``PartitionStrategy(params, Ve_max)``), which Lemma 2 says captures. Returns the ``Play``.
    """
    return play_cycles(params, [(cycle, periods, fixed)], record=record, samples=samples, max_events=max_events)[0]


def play_cycles(params: GameParameters, runs, *, record: bool = True, samples: int = 24, max_events: int | None = None):
    """:func:`play_cycle` for several ``(cycle, periods, fixed)`` runs in one simulator batch (the same Plays, in order).

    The runs share the players (one ``Gamma_P(Ve(t))`` evader, each run with its cycle's schedule), so
    the simulator evaluates them together round by round.
    """
    L = _loop(params)
    matches = [Match(L.fixed if fixed else L.pursuer, L.evader, [c.q[0]], [c.q[1]], schedule=c.schedule(),
                     t_max=periods * c.period, max_events=int(10 * periods + 200) if max_events is None else max_events)
               for c, periods, fixed in runs]
    return simulate_matches(params, matches, record=record, samples=samples)


def reference_period(params: GameParameters, cycle: "Cycle", rel_tol: float = 1e-8) -> dict:
    """One period of the cycle replayed independently (:func:`verify.paper.game.crosscheck.reference_play`: ``solve_ivp`` on
    Eq. (1), the speed schedule read pointwise), from ``q``: it must return to ``q`` as the exact return map does.

    Returns the reference's end state, its distance from ``q``, the tolerance ``rel_tol (l + Vp period) max(1, lam)``
    (``lam`` the largest Floquet modulus: one period amplifies a start error by at most that) and ``agrees``.
    """
    L = _loop(params)
    r = reference_play(params, L.pursuer, L.evader, float(cycle.q[0]), float(cycle.q[1]), schedule=cycle.schedule(),
                       t_max=cycle.period, max_events=400)
    lam = max(1.0, max(abs(m) for m in cycle.multipliers))
    tol = rel_tol * (params.l + params.Vp_max * cycle.period) * lam
    gap = float(np.hypot(r.x_end - cycle.q[0], r.y_end - cycle.q[1])) if r.ended_by == "t_max" else float("nan")
    return {"method": "one period from q by scipy.integrate.solve_ivp (DOP853, rtol 1e-12, atol 1e-13) on Eq. (1) with "
                      "the schedule read pointwise (verify.paper.game.crosscheck.reference_play)",
            "ended_by": r.ended_by, "t_end": r.t_end, "end": [r.x_end, r.y_end], "distance_from_q": gap,
            "tolerance": tol, "tolerance_reason": TOLERANCE_REASON + f"; times the largest Floquet modulus {lam:.6g}",
            "agrees": bool(r.ended_by == "t_max" and gap <= tol)}


def period_states(cycle: Cycle, traj: Trajectory) -> tuple[np.ndarray, np.ndarray]:
    """The recorded states at ``t = k * period`` (``k = 1, 2, ...``) and their distances from ``q``.

    Returns ``(states, drift)`` of shapes ``(2, K)`` and ``(K,)``. The segments end at the schedule's edges,
    so those times are recorded points (matched to ``1e-9``).
    """
    a = traj.arrays()
    t = a["t"]
    K = int(np.floor(t[-1] / cycle.period + 1e-9))
    tk = cycle.period * np.arange(1, K + 1)
    idx = np.clip(np.searchsorted(t, tk - 1e-9 * (1 + tk)), 0, t.size - 1)
    ok = np.abs(t[idx] - tk) <= 1e-9 * (1 + tk)
    idx = idx[ok]
    st = np.stack([a["x"][idx], a["y"][idx]])
    return st, np.hypot(st[0] - cycle.q[0], st[1] - cycle.q[1])
