"""Minimum-time optimal control with CasADi (IPOPT): an independent check of the partition and the value.

The realistic space: the pursuer starts at the origin heading along the world y-axis, so
the reduced and the world coordinates coincide at ``t = 0``; the evader starts at ``(x0, y0)``
and runs on a straight line in the world (the adjoint shows that its optimal motion is
one) in the direction ``alpha`` measured clockwise from the initial heading, at ``speed``.
The pursuer's problem is solved two ways:

* **general**: multiple shooting on ``N`` intervals with piecewise-constant wheel speeds in
  ``[-Vp, Vp]`` and free final time, each interval integrated exactly (a unicycle arc); no
  assumption on the control structure, several initial guesses;
* **structured**: rotate in place for ``t1``, then drive straight for ``t2`` (both rotation
  senses, forwards or backwards), closed-form positions, free ``t1, t2``.

The evader's problem maximizes the pursuer's minimum time over ``alpha`` (outer scan and
bounded refinement over the structured inner problem); its maximizer is the evader's
optimal direction and its maximum the game value at that state. Functions are built once
per process and reused.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from scipy.optimize import minimize_scalar

from verify.core.procs import fork_pool
from verify.paper.params import GameParameters

__all__ = ["PursuerSolution", "structured_min_time", "general_min_time", "EvaderOptimum", "evader_optimum",
           "capture_time_closed_form", "straight_times", "solve_state", "solve_batch", "best_reply_scan",
           "best_straight_line", "reply_by_turn_sense", "is_turn_tie", "TURN_TIE_TOL", "lower_bound",
           "classify_bound", "BOUND_RTOL", "BOUND_MEANING"]

#: two rotation senses whose replies differ by at most this (relative) are tied (the solves are accurate to ~1e-8)
TURN_TIE_TOL = 1e-6

#: a line bound ``L`` and the synthesis' ``V`` are told apart beyond ``BOUND_RTOL (1 + V)`` (see :func:`classify_bound`)
BOUND_RTOL = 1e-5

#: what each class of :func:`classify_bound` says about the synthesis' V, the paper's value
BOUND_MEANING = {
    "above": ("the evader's committed line forces a capture later than V against the pursuer's best reply: the value is "
              "at least L > V, so V is not the value (counts against the synthesis)"),
    "within": ("the evader's best line forces V (to the tolerance): the value is at least V, so V is attained from below "
               "(a lower-bound match; that the pursuer can also hold the evader to V is not tested by this method)"),
    "below": ("consistent, not confirmed: the evader's best committed line forces less than V, so the line is not the "
              "evader's optimal play there and this method bounds the value neither at V nor above it"),
    "undecided": "no finite bound (no reply found) or no synthesis value: neither confirms nor refutes",
}

#: "expand": the MX graph as SX, whose derivatives evaluate ~10x faster (a general solve 110 -> 50 ms; same optima)
_IPOPT = {"expand": True, "ipopt.print_level": 0, "print_time": 0, "ipopt.sb": "yes", "ipopt.tol": 1e-10,
          "ipopt.max_iter": 600, "ipopt.acceptable_tol": 1e-8}


@dataclass
class PursuerSolution:
    """The pursuer's minimum time against one straight-line evader.

    ``first_action`` is ``"straight"``, ``"rotate_cw"`` (clockwise, towards the right,
    ``u = (+Vp, -Vp)``), ``"rotate_ccw"`` or ``"backward"``; ``phases`` the durations of the
    rotation and straight phases (structured) or as read off the general solution;
    ``converged`` is IPOPT's verdict; ``status`` its return status.
    """

    T: float
    first_action: str
    phases: tuple[float, float]
    converged: bool
    status: str
    method: str
    controls: np.ndarray | None = None   # (2, N) for the general formulation
    times: np.ndarray | None = None
    states: np.ndarray | None = None     # (3, N+1): px, py, theta
    switches: int | None = None
    extra: dict = field(default_factory=dict)


def _evader_velocity(alpha: float, speed: float) -> np.ndarray:
    return speed * np.array([math.sin(alpha), math.cos(alpha)])


_COMBOS = ((1, 1), (1, -1), (-1, 1), (-1, -1))


def straight_times(params: GameParameters, x0, y0, alpha, speed, t1, rot: int, drive: int) -> np.ndarray:
    """Straight-phase time after rotating ``t1`` (sense ``rot`` = +1 clockwise) then driving ``drive`` = +-1, vectorized
    over ``alpha`` and ``t1`` (broadcast): the smallest root of ``|E(t1) + w t| = l`` (``w`` the evader's velocity minus
    the pursuer's); 0 if the evader is already within ``l`` at ``t1``, ``inf`` if the straight phase never captures."""
    Vp, b, l = params.Vp_max, params.b, params.l
    alpha, t1 = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(t1, float))
    ex, ey = speed * np.sin(alpha), speed * np.cos(alpha)
    E1x, E1y = x0 + ex * t1, y0 + ey * t1
    th = np.pi / 2 - rot * Vp * t1 / b
    wx, wy = ex - drive * Vp * np.cos(th), ey - drive * Vp * np.sin(th)
    A, B, C = wx * wx + wy * wy, 2 * (E1x * wx + E1y * wy), E1x * E1x + E1y * E1y - l * l
    disc = B * B - 4 * A * C
    with np.errstate(invalid="ignore", divide="ignore"):
        tt = (-B - np.sqrt(np.maximum(disc, 0.0))) / (2 * A)
    tt = np.where((A > 0) & (disc >= 0) & (B < 0), tt, np.inf)
    return np.where(C <= 0, 0.0, tt)


def capture_time_closed_form(params: GameParameters, x0, y0, alpha, speed, t1: float, rot: int, drive: int) -> float:
    """:func:`straight_times` at one point (for the scalar refinements)."""
    return float(straight_times(params, x0, y0, alpha, speed, t1, rot, drive))


@lru_cache(maxsize=8)
def _structured_solver(l: float, b: float, Vp: float):
    import casadi as ca   # lazy: CasADi loads in seconds, and only the solves need it
    opti = ca.Opti()
    t1, t2 = opti.variable(), opti.variable()
    p = opti.parameter(6)  # x0, y0, ex, ey (evader velocity), rot, drive
    th = ca.pi / 2 - p[4] * Vp * t1 / b
    P = p[5] * Vp * t2 * ca.vertcat(ca.cos(th), ca.sin(th))
    E = ca.vertcat(p[0], p[1]) + (t1 + t2) * ca.vertcat(p[2], p[3])
    opti.minimize(t1 + t2)
    opti.subject_to(ca.sumsqr(E - P) <= l * l)
    opti.subject_to(opti.bounded(0, t1, math.pi * b / Vp))
    opti.subject_to(t2 >= 0)
    opti.solver("ipopt", _IPOPT)
    return opti, t1, t2, p


def _refine_closed_form(params, x0, y0, alpha, speed, grid, k, rot, drive, ipopt_status):
    """Bounded 1-D minimization of ``t1 + straight time(t1)`` around grid point ``k``: ``(t1, t2, ok, status)``."""
    f = lambda t: t + capture_time_closed_form(params, x0, y0, alpha, speed, t, rot, drive)
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
    res = minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
    a = float(res.x) if res.success and res.fun <= f(grid[k]) else float(grid[k])
    c = capture_time_closed_form(params, x0, y0, alpha, speed, a, rot, drive)
    return a, c, bool(res.success and math.isfinite(c)), f"{ipopt_status}; refined on the closed form"


def structured_min_time(params: GameParameters, x0: float, y0: float, alpha: float, speed: float,
                        combos=_COMBOS) -> PursuerSolution:
    """Rotate-then-straight, solved with CasADi for each rotation sense and driving direction; the best is returned.

    ``combos`` lists the ``(rot, drive)`` pairs allowed (``rot = +1`` clockwise, ``drive = +1``
    forwards). Each combination starts from the best point of a dense scan of the closed form over ``t1``.
    """
    if math.hypot(x0, y0) <= params.l:
        return PursuerSolution(0.0, "captured", (0.0, 0.0), True, "inside the capture disc", "structured")
    opti, t1, t2, p = _structured_solver(params.l, params.b, params.Vp_max)
    v = _evader_velocity(alpha, speed)
    best = None
    grid = np.linspace(0, math.pi * params.b / params.Vp_max, 121)
    for rot, drive in combos:
        ts = straight_times(params, x0, y0, alpha, speed, grid, rot, drive)
        k = int(np.argmin(grid + ts))
        if not math.isfinite(ts[k]):
            continue
        opti.set_value(p, [x0, y0, v[0], v[1], rot, drive])
        opti.set_initial(t1, grid[k])
        opti.set_initial(t2, ts[k])
        try:
            sol = opti.solve()
            a, c = float(sol.value(t1)), float(sol.value(t2))
            ok, status = True, sol.stats()["return_status"]
        except RuntimeError:
            # IPOPT can stop (e.g. "Infeasible_Problem_Detected") from a feasible start; the problem is 1-D in t1
            # with t2 in closed form, so refine the scan's best point directly instead of keeping the grid point
            a, c, ok, status = _refine_closed_form(params, x0, y0, alpha, speed, grid, k, rot, drive,
                                                   opti.stats()["return_status"])
        T = a + c
        if best is None or T < best.T - 1e-12:
            if a <= 1e-7:
                act = "straight" if drive > 0 else "backward"
            else:
                act = "rotate_cw" if rot > 0 else "rotate_ccw"
            best = PursuerSolution(T, act, (a, c), ok, status, "structured", extra={"rot": rot, "drive": drive})
    if best is None:
        return PursuerSolution(math.inf, "none", (math.nan, math.nan), False, "no feasible structured play", "structured")
    return best


@lru_cache(maxsize=8)
def _general_solver(l: float, b: float, Vp: float, N: int, expand: bool = True):
    """The multiple-shooting NLP, built once per ``(l, b, Vp, N)``; ``expand=False`` keeps the MX graph (the
    baseline of ``make bench``)."""
    import casadi as ca   # lazy: CasADi loads in seconds, and only the solves need it
    opti = ca.Opti()
    Xs = opti.variable(3, N + 1)   # px, py, theta
    U = opti.variable(2, N)
    T = opti.variable()
    p = opti.parameter(4)          # x0, y0, evader velocity
    T_max = opti.parameter()       # a parameter, not a constant: one solver per (l, b, Vp, N), not per state
    dt = T / N
    opti.minimize(T)
    start = Xs[:, 0] == ca.vertcat(0, 0, ca.pi / 2)
    opti.subject_to(start)
    for k in range(N):
        nu = (U[0, k] + U[1, k]) / 2
        om = (U[1, k] - U[0, k]) / (2 * b)
        z = om * dt / 2
        sinc = ca.if_else(ca.fabs(z) < 1e-6, 1 - z * z / 6, ca.sin(z) / z)
        mid = Xs[2, k] + z
        nxt = ca.vertcat(Xs[0, k] + nu * dt * sinc * ca.cos(mid), Xs[1, k] + nu * dt * sinc * ca.sin(mid), Xs[2, k] + om * dt)
        opti.subject_to(Xs[:, k + 1] == nxt)   # the exact arc of a unicycle with constant (nu, omega)
    opti.subject_to(opti.bounded(-Vp, ca.vec(U), Vp))
    opti.subject_to(opti.bounded(0, T, T_max))
    E = ca.vertcat(p[0], p[1]) + T * ca.vertcat(p[2], p[3])
    opti.subject_to(ca.sumsqr(E - Xs[:2, N]) <= l * l)
    opti.solver("ipopt", {**_IPOPT, "expand": bool(expand)})
    return opti, Xs, U, T, p, start, T_max


def _rollout(U: np.ndarray, dt: float, b: float) -> np.ndarray:
    """Integrate piecewise-constant wheel speeds exactly from the origin, heading pi/2: shape ``(3, N+1)``."""
    X = np.zeros((3, U.shape[1] + 1))
    X[2, 0] = math.pi / 2
    for k in range(U.shape[1]):
        nu, om = (U[0, k] + U[1, k]) / 2, (U[1, k] - U[0, k]) / (2 * b)
        z = om * dt / 2
        sinc = 1 - z * z / 6 if abs(z) < 1e-6 else math.sin(z) / z
        mid = X[2, k] + z
        X[:, k + 1] = X[0, k] + nu * dt * sinc * math.cos(mid), X[1, k] + nu * dt * sinc * math.sin(mid), X[2, k] + om * dt
    return X


def _first_action(u1: float, u2: float, Vp: float) -> str:
    if abs(u1 - u2) < 0.2 * Vp:
        return "straight" if u1 + u2 > 0 else "backward"
    return "rotate_cw" if u1 > u2 else "rotate_ccw"


def general_min_time(params: GameParameters, x0: float, y0: float, alpha: float, speed: float, N: int = 40,
                     T_max: float | None = None, guesses: int = 3, warm: PursuerSolution | None = None,
                     structured: PursuerSolution | None = None, expand: bool = True) -> PursuerSolution:
    """Multiple shooting, no assumed structure; the best of ``guesses`` initial guesses (the last from the structured play).

    ``warm``, a converged general solution of a neighbouring state with the same ``N`` (its controls,
    states and final time), is tried first, then the structured guess, then the others; as without
    ``warm`` the search stops once the best converged solution has survived one more guess, and a
    failed warm start leaves no trace. The problem is not convex: from a warm start the search can
    reach a better local minimum than the cold guesses do. ``structured``, the
    :func:`structured_min_time` reply at the same state and ``alpha`` if the caller has it, saves solving it again.
    ``expand=False`` solves on the unexpanded MX graph (the same optimum, about twice slower: ``make bench``).
    """
    if math.hypot(x0, y0) <= params.l:
        return PursuerSolution(0.0, "captured", (0.0, 0.0), True, "inside the capture disc", "general")
    Vp, b = params.Vp_max, params.b
    r0 = math.hypot(x0, y0)
    T_max = T_max if T_max is not None else 4 * (r0 + params.l) / (Vp - speed) + 4 * math.pi * b / Vp
    v = _evader_velocity(alpha, speed)
    st = structured if structured is not None else structured_min_time(params, x0, y0, alpha, speed)
    opti, Xs, U, T, p, start, tmax = _general_solver(params.l, b, Vp, N, expand)
    opti.set_value(p, [x0, y0, v[0], v[1]])
    opti.set_value(tmax, float(T_max))
    inits = []
    Tg = st.T if math.isfinite(st.T) else r0 / (Vp - speed)
    inits.append(("straight", np.tile([[Vp], [Vp]], (1, N)), Tg * 1.2))
    side = 1 if x0 >= 0 else -1
    inits.append(("rotate-toward", np.tile([[side * Vp], [-side * Vp]], (1, N)) * 0.5, Tg * 1.5))
    if math.isfinite(st.T) and guesses >= 3:
        rot, drive = st.extra["rot"], st.extra["drive"]
        k1 = int(round(N * st.phases[0] / max(st.T, 1e-12)))
        Ug = np.zeros((2, N))
        Ug[:, :k1] = [[rot * Vp], [-rot * Vp]]
        Ug[:, k1:] = [[drive * Vp], [drive * Vp]]
        inits.append(("structured", Ug, st.T))
    best = None
    attempts = []
    for name, Ug, Tg in inits[:guesses]:
        attempts += [(name + "/rollout", Ug, Tg, _rollout(Ug, Tg / N, b)),  # states consistent with the controls
                     (name + "/at-rest", Ug, Tg, np.tile([[0.0], [0.0], [math.pi / 2]], (1, N + 1)))]
    if (warm is not None and warm.converged and warm.controls is not None and warm.states is not None
            and warm.controls.shape == (2, N) and 0 < warm.T < T_max):
        # the neighbour's solution, then the structured guess (the usual winner; it also guards against a warm
        # start from a worse local minimum), then the others in the usual order
        names = [a[0] for a in attempts]
        k = names.index("structured/rollout") if "structured/rollout" in names else None
        attempts = ([("warm", warm.controls, warm.T, warm.states)] + ([attempts[k]] if k is not None else [])
                    + [a for j, a in enumerate(attempts) if j != k])
    for name, Ug, Tg, Xg in attempts:
        if best is not None and best.converged and best.extra.get("attempts", 0) >= 2:
            break
        opti.set_initial(U, Ug)
        opti.set_initial(T, Tg)
        opti.set_initial(Xs, Xg)
        try:
            sol = opti.solve()
            ok = True
            Tv, Uv, Xv = float(sol.value(T)), np.array(sol.value(U)), np.array(sol.value(Xs))
            lam0 = np.array(sol.value(opti.dual(start))).ravel()
            status = sol.stats()["return_status"]
        except RuntimeError:
            ok = False
            status = opti.stats()["return_status"]
            Tv, Uv, Xv = float(opti.debug.value(T)), np.array(opti.debug.value(U)), np.array(opti.debug.value(Xs))
        if name == "warm" and not ok:
            continue  # a failed warm start leaves no trace: the usual guesses decide
        if ok and (best is None or not best.converged or Tv < best.T - 1e-9):
            acts = [_first_action(Uv[0, k], Uv[1, k], Vp) for k in range(N)]
            switches = sum(1 for a, c in zip(acts, acts[1:]) if a != c)
            rot_t = Tv / N * sum(1 for a in acts if a.startswith("rotate"))
            best = PursuerSolution(Tv, acts[0], (rot_t, Tv - rot_t), True, status, "general", controls=Uv,
                                   times=np.linspace(0, Tv, N + 1), states=Xv, switches=switches,
                                   extra={"initial_guess": name, "structured_T": st.T,
                                          # multiplier of the initial-state constraint: -dT*/d(P0, theta0); by translation
                                          # invariance lam0[:2] = dT*/dE0, the costate (grad V at the evader's optimum)
                                          "costate0": lam0.tolist()})
        if best is not None:
            best.extra["attempts"] = best.extra.get("attempts", 0) + 1
        elif best is None and not ok:
            best = PursuerSolution(math.nan, "none", (math.nan, math.nan), False, status, "general",
                                   extra={"initial_guess": name})
    best.extra["warm_started"] = attempts[0][0] == "warm"
    return best


@dataclass
class EvaderOptimum:
    """The evader's best straight-line direction ``alpha`` and the value (the pursuer's minimum time against it)."""

    alpha: float
    value: float
    pursuer: PursuerSolution
    scanned: int


def evader_optimum(params: GameParameters, x0: float, y0: float, speed: float, n_scan: int = 72) -> EvaderOptimum:
    """Maximize the structured minimum time over ``alpha``: a scan, then a bounded refinement around the best."""
    if math.hypot(x0, y0) <= params.l:
        return EvaderOptimum(0.0, 0.0, structured_min_time(params, x0, y0, 0.0, speed), 0)
    f = lambda a: structured_min_time(params, x0, y0, a, speed).T
    grid = np.linspace(-math.pi, math.pi, n_scan, endpoint=False)
    vals = np.array([f(a) for a in grid])
    k = int(np.argmax(vals))
    h = 2 * math.pi / n_scan
    res = minimize_scalar(lambda a: -f(a), bounds=(grid[k] - h, grid[k] + h), method="bounded",
                          options={"xatol": 1e-9})
    a = float(res.x) if -res.fun >= vals[k] else float(grid[k])
    return EvaderOptimum(a, f(a), structured_min_time(params, x0, y0, a, speed), n_scan + int(res.nfev))


def _solve_one(args, warm: PursuerSolution | None = None) -> tuple[dict, PursuerSolution | None]:
    pd, x, y, speed, n_scan, do_general, outer = args
    p = GameParameters(**{k: pd[k] for k in ("l", "b", "Vp_max", "Ve_max", "Ve", "q1")})
    if outer == "ipopt":
        e = evader_optimum(p, x, y, speed, n_scan=n_scan)
        value, alpha, reply = e.value, e.alpha, e.pursuer
        out = {"x": x, "y": y, "speed": speed, "value": value, "alpha": alpha, "outer": "ipopt"}
    else:
        # the outer maximization solver-free (closed-form best replies, :func:`best_straight_line`); IPOPT then
        # solves the pursuer's reply at the evader's line: the lower bound is the smaller of the two replies
        scan_value, alpha = best_straight_line(p, x, y, speed, n_alpha=2 * n_scan)
        reply = structured_min_time(p, x, y, alpha, speed)
        value = min(scan_value, reply.T)
        out = {"x": x, "y": y, "speed": speed, "value": value, "alpha": alpha, "outer": "scan",
               "scan_value": scan_value, "ipopt_reply_T": reply.T}
    out.update(action=reply.first_action, phases=list(reply.phases), structured_converged=reply.converged)
    if value > 0:
        out["turn_times"] = list(reply_by_turn_sense(p, x, y, alpha, speed))   # (clockwise, counter-clockwise, none)
    g = None
    if do_general and value > 0:
        g = general_min_time(p, x, y, alpha, speed, N=60, warm=warm, structured=reply)
        out.update(general_T=g.T, general_action=g.first_action, general_switches=g.switches,
                   general_converged=g.converged, general_status=g.status,
                   # the first interval's wheel speeds: a rotation shorter than one interval shows only as their difference
                   general_u0=g.controls[:, 0].tolist() if g.controls is not None else None)
    return out, g


def solve_state(args) -> dict:
    """One state for a batch: the evader's best straight line, the pursuer's structured and general responses.

    ``args`` is ``(params_dict, x, y, speed, n_scan, general, outer)``; returns plain floats and strings.
    """
    return _solve_one(args)[0]


def _solve_chain(work: list) -> list[dict]:
    """Solve states in turn, each general solve warm-started from the last converged one before it."""
    out, warm = [], None
    for args in work:
        rec, g = _solve_one(args, warm)
        if g is not None and g.converged and g.controls is not None:
            warm = g
        out.append(rec)
    return out


def _neighbour_order(states: list[tuple[float, float]]) -> list[int]:
    """A greedy nearest-neighbour chain through the states, from the one of smallest polar angle."""
    if not states:
        return []
    pts = np.array(states, dtype=float).reshape(-1, 2)
    left = np.ones(len(pts), dtype=bool)
    i = int(np.lexsort((np.hypot(pts[:, 0], pts[:, 1]), np.arctan2(pts[:, 1], pts[:, 0])))[0])
    order = []
    while True:
        order.append(i)
        left[i] = False
        if not left.any():
            return order
        d = np.hypot(*(pts[left] - pts[i]).T)
        i = int(np.flatnonzero(left)[np.argmin(d)])


#: warm-start chains of :func:`solve_batch` (independent of the number of workers)
_CHAINS = 8


def solve_batch(params: GameParameters, states, speed: float, jobs: int = 2, n_scan: int = 72, general: bool = True,
                warm_start: bool = True, outer: str = "scan", chains: int | None = None):
    """Solve many states (a list of ``(x, y)``) in a process pool; results in the order of ``states``.

    ``outer`` is how the evader's best straight line is found: ``"scan"`` (default) by the solver-free
    closed-form maximization :func:`best_straight_line` over ``2 n_scan`` headings, IPOPT then solving the
    pursuer's reply to that line (``value`` is the smaller of the two replies, ``scan_value`` and
    ``ipopt_reply_T`` both recorded); ``"ipopt"`` by :func:`evader_optimum` (an IPOPT solve per scanned
    heading, ``n_scan`` of them): about 20 times slower, kept to confirm the scan on a sample.

    With ``warm_start`` (and ``general``) the states are chained nearest neighbour to nearest
    neighbour and cut into ``chains`` contiguous chunks (default eight, one below four states; never ``jobs``,
    so the answers do not depend on the workers), one task each; within a chunk every general solve starts
    from the previous state's solution (:func:`general_min_time`, ``warm``).
    """
    if outer not in ("scan", "ipopt"):
        raise ValueError(f"outer must be 'scan' or 'ipopt', not {outer!r}")
    pd = {"l": params.l, "b": params.b, "Vp_max": params.Vp_max, "Ve_max": params.Ve_max, "Ve": params.Ve,
          "q1": tuple(params.q1)}
    work = [(pd, float(x), float(y), float(speed), n_scan, general, outer) for x, y in states]
    if not (warm_start and general):
        if jobs <= 1 or len(work) < 4:
            return [solve_state(w) for w in work]
        with fork_pool(jobs) as pool:
            return list(pool.map(solve_state, work, chunksize=max(1, len(work) // (4 * jobs))))
    order = _neighbour_order([(w[1], w[2]) for w in work])
    # a fixed number of chains, whatever ``jobs``: each starts cold, so the answers do not depend on the workers
    # (eight balance two to four workers; fewer than four states form one chain)
    n_chains = chains if chains is not None else (1 if len(order) < 4 else min(len(order), _CHAINS))
    chunks = [c.tolist() for c in np.array_split(np.array(order), max(1, min(len(order), n_chains)))]
    if jobs <= 1 or len(chunks) == 1:
        solved = [_solve_chain([work[i] for i in c]) for c in chunks]
    else:
        with fork_pool(jobs) as pool:
            solved = list(pool.map(_solve_chain, [[work[i] for i in c] for c in chunks]))
    out: list = [None] * len(work)
    for chunk, recs in zip(chunks, solved):
        for i, rec in zip(chunk, recs):
            out[i] = rec
    return out


def best_reply_scan(params: GameParameters, x0: float, y0: float, alpha: float, speed: float, t_hi: float,
                    n: int = 20001) -> float:
    """The pursuer's best rotate-then-straight reply to the straight-line evader ``alpha``, by a dense scan.

    No solver: ``min over t1 in [0, t_hi]`` and the four (turn sense, drive sense) pairs of
    ``t1 + straight time`` (closed form, :func:`straight_times`), refined by a bounded 1-D search
    around the best grid point. An IPOPT-free check of :func:`structured_min_time`.
    """
    return _best_reply(params, x0, y0, alpha, speed, np.linspace(0.0, t_hi, n))


def _best_reply(params: GameParameters, x0: float, y0: float, alpha: float, speed: float, t1: np.ndarray,
                combos=_COMBOS) -> float:
    """``min`` over the grid ``t1`` and the (turn, drive) pairs ``combos`` of ``t1 + straight time``, each pair refined
    by a bounded search around its best grid point."""
    best = math.inf
    for rot, drive in combos:
        vals = t1 + straight_times(params, x0, y0, alpha, speed, t1, rot, drive)
        k = int(np.argmin(vals))
        best = min(best, float(vals[k]))
        if not math.isfinite(vals[k]):
            continue
        f = lambda t: t + capture_time_closed_form(params, x0, y0, alpha, speed, t, rot, drive)
        lo, hi = t1[max(k - 1, 0)], t1[min(k + 1, t1.size - 1)]
        with np.errstate(invalid="ignore"):   # the bracket may touch an infinite (no capture) reply: inf - inf inside
            res = minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 1e-13})
        if res.success:
            best = min(best, float(res.fun))
    return best


def reply_by_turn_sense(params: GameParameters, x0: float, y0: float, alpha: float, speed: float,
                        n_t1: int = 2001) -> tuple[float, float, float]:
    """The pursuer's best rotate-then-straight reply to the line ``alpha`` by rotation sense, solver-free:
    ``(T clockwise, T counter-clockwise, T without rotation)`` (either drive direction; a reply with no rotation
    is among both senses' replies, so a pursuer that need not turn has equal first two entries).

    Against the evader's best line beside the dispersal surface the two senses are equal and both beat driving
    straight away (the evader's maximum of the pursuer's minimum lies where the two turns cross): there the OCP's
    first action is a tie, not a choice (:func:`is_turn_tie`).
    """
    t1 = np.linspace(0.0, math.pi * params.b / params.Vp_max, n_t1)
    cw, ccw = (_best_reply(params, x0, y0, alpha, speed, t1, combos=((rot, 1), (rot, -1))) for rot in (1, -1))
    none = float(min(straight_times(params, x0, y0, alpha, speed, 0.0, 1, d) for d in (1, -1)))
    return cw, ccw, none


def is_turn_tie(times, rtol: float = 1e-6) -> bool:
    """Whether the two rotation senses of :func:`reply_by_turn_sense` tie to ``rtol (1 + T)`` and both beat not turning."""
    cw, ccw, none = (float(t) for t in times)
    if not (math.isfinite(cw) and math.isfinite(ccw)):
        return False
    tol = rtol * (1 + min(cw, ccw))
    return abs(cw - ccw) <= tol and max(cw, ccw) < none - tol


def best_straight_line(params: GameParameters, x0: float, y0: float, speed: float, n_alpha: int = 144,
                       n_t1: int = 2001, scan: dict | None = None) -> tuple[float, float]:
    """The evader's best committed straight line against the pursuer's best rotate-then-straight reply, solver-free.

    ``max over alpha`` of ``min over t1 in [0, pi b/Vp]`` and the four (turn, drive) pairs of the closed-form
    capture time (:func:`straight_times`): a scan over ``alpha`` (``n_alpha`` headings) and ``t1``
    (``n_t1`` points), then a bounded search in ``alpha`` around the best heading with the reply refined in
    ``t1`` on the closed form. Returns ``(value, alpha)``; ``alpha`` clockwise from the initial heading. A ``scan``
    dict receives what the heading scan covered, measured from its grid: ``headings`` (how many) and ``arc`` (the
    shortest arc of the circle holding them, :func:`verify.core.coverage.circle_arc`); nothing inside the disc.
    """
    if math.hypot(x0, y0) <= params.l:
        return 0.0, 0.0
    t_hi = math.pi * params.b / params.Vp_max
    t1 = np.linspace(0.0, t_hi, n_t1)
    reply = lambda a: _best_reply(params, x0, y0, a, speed, t1)
    grid = np.linspace(-math.pi, math.pi, n_alpha, endpoint=False)
    if scan is not None:
        from verify.core.coverage import circle_arc
        scan.update(headings=int(np.unique(grid).size), arc=circle_arc(grid))
    tc = np.linspace(0.0, t_hi, 241)[None, :]
    coarse = np.min([(tc + straight_times(params, x0, y0, grid[:, None], speed, tc, rot, drive)).min(axis=1)
                     for rot, drive in _COMBOS], axis=0)
    k = int(np.argmax(coarse))
    h = 2 * math.pi / n_alpha
    with np.errstate(invalid="ignore"):
        res = minimize_scalar(lambda a: -reply(a), bounds=(grid[k] - h, grid[k] + h), method="bounded",
                              options={"xatol": 1e-10})
    a_best = float(res.x)
    v_best, v_grid = reply(a_best), reply(float(grid[k]))
    return (v_best, a_best) if v_best >= v_grid else (v_grid, float(grid[k]))


# ----- an OCP row read as a bound on the value -------------------------------------------------------------------
def lower_bound(row: dict) -> float:
    """The evader's line bound at one solved state: the smaller of the rotate-then-straight reply and the converged
    unstructured reply (both are pursuer plays against the same committed line; the value is at least the best reply)."""
    L = float(row["ocp_value"])
    g = row.get("general_T")
    if row.get("general_converged") and g is not None and math.isfinite(g):
        L = min(L, float(g))
    return L


def classify_bound(L: float, V: float, rtol: float = BOUND_RTOL) -> str:
    """Compare a lower bound ``L`` on the game value (the evader's best committed straight line against the pursuer's
    best reply, Sec. 4.4's adjoint: the evader's optimal motion is a straight line) with the synthesis' ``V``.

    Returns ``"above"`` (``L > V + tol``: V is not the value), ``"within"`` (``|L - V| <= tol``: the line forces V),
    ``"below"`` (``L < V - tol``: consistent with V, not a confirmation) or ``"undecided"`` (a side not finite), with
    ``tol = rtol (1 + |V|)`` (:data:`BOUND_MEANING`). A bound below the synthesis never counts against it.
    """
    if not (math.isfinite(L) and math.isfinite(V)):
        return "undecided"
    tol = rtol * (1 + abs(V))
    return "above" if L > V + tol else "below" if L < V - tol else "within"
