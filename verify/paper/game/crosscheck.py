"""The independent integration of a closed-loop play, and the comparison a claim records (issue 15, item 3).

:func:`verify.paper.game.play.simulate` integrates each segment in closed form (arcs, the evader's run as the
schedule's integral, a special path for the sliding along the y-axis). :func:`reference_play` plays the same game
with nothing of that: ``scipy.integrate.solve_ivp`` (DOP853) on Eq. (1) in the reduced frame, the pursuer's heading
integrated beside it (it turns the evader's world direction into that frame), the evader's speed read pointwise from
its schedule (``Ve(t)``, never its closed-form ``distance``), both strategies evaluated pointwise. Each pursuer
control is held until an event, located by SciPy's event search on "the control changed" and on ``|q| - l``.

The sliding along the y-axis (the US, and the segment Y where it continues) is the one motion an integrator of the
unconstrained field cannot follow: on either side the feedback rotates toward the axis, so it chatters. Where a
control change lands on the axis (``|x| <= axis_tol (1 + |y|)``), the controls read there (``x = 0``) go straight
and the evader's reduced-frame ``x``-velocity there vanishes, the state slides (Filippov's motion on the surface):
``x = 0`` and ``y' = -nu + Ve(t) cos v2(0, y)`` until the controls read on the axis change or capture.

:func:`cross_check` replays games a claim counts and compares capture times and capture points with the exact
simulation; :func:`reference_sampled` does the same for the sampled-data loop of :mod:`verify.paper.game.play.sampled`, whose
holds are general arcs (forward speed and turn rate both non-zero for the pursuit laws), each hold integrated here.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from verify.paper.params import GameParameters
from verify.paper.game.protocols import Evader, Pursuer, SpeedSchedule, require
from verify.paper.game.play import play_sampled   # the loop under test, by cross_check_sampled only: the references never use it

__all__ = ["ReferencePlay", "reference_play", "simulate_reference", "SampledReference", "reference_sampled", "cross_check_sampled",
           "Game", "CrossCheck", "cross_check",
           "games_of", "REL_TOL", "TOLERANCE_REASON", "SAMPLED_TOLERANCE_REASON"]

#: relative tolerance of a cross-check: |dT| <= REL_TOL (l / Vp_max + J), |dq| <= REL_TOL (l + Vp_max J)
REL_TOL = 1e-8

#: why REL_TOL (recorded with every comparison)
TOLERANCE_REASON = (
    "solve_ivp (DOP853) runs at rtol 1e-12, atol 1e-13 per step and the exact simulator's integrated segments at a local "
    "error of 1e-12, over at most a few hundred steps of a game lasting a few l/Vp: the global error of either is "
    "below 1e-10 (measured differences 1e-11 to 2e-10); both locate events to a few ulps of t (SciPy's brentq on the "
    "dense output to 4 eps, the simulator's bisection to 4 ulps), and a transversal capture turns a state error into "
    "a time error of the same size (the distance shrinks at a rate of order Vp). 1e-8 (l/Vp + J) is fifty times the "
    "largest difference measured and far below what a fault of the motion makes (a 1% change of a speed or a distance "
    "moves J by about 1e-3)")


#: why REL_TOL for the sampled-data loop
SAMPLED_TOLERANCE_REASON = (
    "the loop's holds are closed forms (rounding only) and the reference's DOP853 runs at rtol 1e-12, atol 1e-13 per "
    "hold, a few hundred holds: the hold-end distances agree to about 1e-12 (measured 1e-15 to 1e-13), and the capture "
    "time is the same interpolation of them; 1e-8 (l/Vp + T) leaves that margin many times over and lies far below a "
    "fault of the arc (a 1% change of nu or omega moves T by about 1e-3). A control decided on the other side of a "
    "discontinuity of a law after a 1e-12 difference would show as a disagreement of order dt, not hide one")


@dataclass(frozen=True)
class ReferencePlay:
    """One game played by :func:`reference_play`.

    ``capture_time`` is ``nan`` unless ``ended_by == "captured"`` (else ``"t_max"``, ``"max_events"`` or
    ``"undefined"``); ``x_end, y_end, t_end`` the final reduced state and time; ``events`` the control phases
    integrated; ``slide_time`` the time spent sliding along the y-axis; ``evaluations`` the right-hand side calls.
    """

    capture_time: float
    ended_by: str
    t_end: float
    x_end: float
    y_end: float
    events: int
    slide_time: float
    evaluations: int


def reference_play(params: GameParameters, pursuer: Pursuer, evader: Evader, x0: float, y0: float, *,
                   schedule: SpeedSchedule | None = None, t_max: float = 60.0, rtol: float = 1e-12, atol: float = 1e-13,
                   max_events: int = 400, axis_tol: float = 1e-9, game: int = 0) -> ReferencePlay:
    """Play one game with ``solve_ivp`` (module docstring); ``game`` is its index for an evader with per-game data."""
    require(pursuer, Pursuer, "pursuer")
    require(evader, Evader, "evader")
    sched = require(evader.schedule if schedule is None else schedule, SpeedSchedule, "schedule")
    b, l = params.b, params.l
    max_step = 0.05 * min(l, b) / params.Vp_max
    g = np.array([game])
    nfev = [0]

    def speed(tt):
        return float(np.asarray(sched(np.array([tt])), float).ravel()[0])

    def controls(x, y, tt, vv):
        u = pursuer.controls(np.array([x]), np.array([y]), np.array([tt]), np.array([vv]))
        return float(np.asarray(u[0]).ravel()[0]), float(np.asarray(u[1]).ravel()[0])

    def reduced_heading(x, y, th, tt, vv):
        """``(sin v2, cos v2)``: the evader's world direction in the pursuer's frame at heading ``th``."""
        w = evader.heading(np.array([x]), np.array([y]), np.array([th]), np.array([tt]), np.array([vv]), games=g)
        wx, wy = float(np.asarray(w[0]).ravel()[0]), float(np.asarray(w[1]).ravel()[0])
        return wx * math.sin(th) - wy * math.cos(th), wx * math.cos(th) + wy * math.sin(th)

    def finish(why, tt, zz, slid, events):
        return ReferencePlay(tt if why == "captured" else math.nan, why, float(tt), float(zz[0]), float(zz[1]), events,
                             slid, nfev[0])

    z = np.array([x0, y0, math.pi / 2], float)
    t, slid, sliding = 0.0, 0.0, False
    for k in range(max_events):
        if math.hypot(z[0], z[1]) <= l:
            return finish("captured", t, z, slid, k)
        v = speed(t)
        c = controls(0.0 if sliding else z[0], z[1], t, v)
        if not all(math.isfinite(a) for a in c):
            return finish("undefined", t, z, slid, k)
        nu, om = 0.5 * (c[0] + c[1]), (c[1] - c[0]) / (2 * b)
        t_next = min(t_max, float(np.asarray(sched.next_change(np.array([t]))).ravel()[0]))

        def rhs(tt, zz, nu=nu, om=om, on_axis=sliding):
            nfev[0] += 1
            vv = speed(tt)
            x = 0.0 if on_axis else zz[0]
            if math.hypot(x, zz[1]) <= l:
                sx, cy = 0.0, 0.0                       # no feedback inside the disc (capture ends the phase first)
            else:
                sx, cy = reduced_heading(x, zz[1], zz[2], tt, vv)
            if on_axis:
                return [0.0, -nu + vv * cy, om]
            return [om * zz[1] + vv * sx, -nu - om * zz[0] + vv * cy, om]

        def changed(tt, zz, c=c, on_axis=sliding):
            vv = speed(tt)
            x = 0.0 if on_axis else zz[0]
            if controls(x, zz[1], tt, vv) != c:
                return -1.0
            if on_axis and abs(reduced_heading(0.0, zz[1], zz[2], tt, vv)[0]) > 1e-12:
                return -1.0                             # the evader leaves the axis
            return 1.0

        def captured(tt, zz, on_axis=sliding):
            return math.hypot(0.0 if on_axis else zz[0], zz[1]) - l

        changed.terminal = captured.terminal = True
        t_start = t
        sol = solve_ivp(rhs, (t, t_next), z, method="DOP853", rtol=rtol, atol=atol, events=[changed, captured],
                        max_step=max_step)
        if sol.t_events[1].size:
            te, ze = float(sol.t_events[1][0]), sol.y_events[1][0]
            return finish("captured", te, ze, slid + (te - t_start if sliding else 0.0), k + 1)
        if sol.t_events[0].size:
            t, z = float(sol.t_events[0][0]), np.array(sol.y_events[0][0], float)
            slid += (t - t_start) if sliding else 0.0
            if sliding:
                sliding = False
                z[0] = 0.0
            elif abs(z[0]) <= axis_tol * (1 + abs(z[1])) and _slides_here(controls, reduced_heading, speed, z, t):
                sliding, z[0] = True, 0.0
                continue
            z = z + 1e-13 * np.asarray(rhs(t, z))       # step off the boundary
        else:
            t, z = float(sol.t[-1]), sol.y[:, -1]
            slid += (t - t_start) if sliding else 0.0
        if t >= t_max:
            return finish("t_max", t, z, slid, k + 1)
    return finish("max_events", t, z, slid, max_events)


def _slides_here(controls, reduced_heading, speed, z, t) -> bool:
    """On the axis at ``(0, z[1])``: the controls read there go straight and the evader's ``x``-velocity vanishes."""
    v = speed(t)
    a1, a2 = controls(0.0, z[1], t, v)
    return math.isfinite(a1) and a1 == a2 and abs(reduced_heading(0.0, z[1], z[2], t, v)[0]) <= 1e-12


def simulate_reference(params: GameParameters, pursuer: Pursuer, evader: Evader, x0: float, y0: float,
                       t_max: float = 60.0, rtol: float = 1e-12, atol: float = 1e-13, max_events: int = 400,
                       schedule: SpeedSchedule | None = None) -> float:
    """The plain baseline's capture time (``nan`` if not captured): :func:`reference_play`,
    ``scipy.integrate.solve_ivp`` (DOP853) on Eq. (1) with events, independent of the simulator's closed forms."""
    return reference_play(params, pursuer, evader, x0, y0, schedule=schedule, t_max=t_max, rtol=rtol, atol=atol,
                          max_events=max_events).capture_time


@dataclass(frozen=True)
class SampledReference:
    """One game of the sampled-data loop played by :func:`reference_sampled`: its capture time (``inf``: not by
    ``t_max``), the holds played and how many of them were general arcs (``nu != 0`` and ``omega != 0``)."""

    capture_time: float
    holds: int
    general_arcs: int


def reference_sampled(params: GameParameters, pursuer, evader: Evader, x0: float, y0: float, speed: float, dt: float,
                      t_max: float = 30.0, rtol: float = 1e-12, atol: float = 1e-13, game: int = 0) -> SampledReference:
    """One game of :func:`verify.paper.game.play.play_sampled`, each hold integrated by ``solve_ivp``.

    The holds are those of the sampled loop (both players decide at ``k dt``, from the state reached here); over a
    hold the pursuer's ``(nu, omega)`` and the evader's world direction are constant and Eq. (1) is integrated with
    the heading (neither the chord form of the pursuer's arc nor the evader's straight segment is used). Capture is
    located as the sampled loop defines it: at the end of the first hold inside the disc, interpolated linearly in the
    distance. ``pursuer``: a :class:`~verify.paper.game.protocols.Pursuer` or a function ``(x, y) -> (u1, u2)``.
    """
    b, l = params.b, params.l
    g = np.array([game])
    z = np.array([x0, y0, math.pi / 2], float)
    d_prev = math.hypot(x0, y0)
    if d_prev <= l:
        return SampledReference(0.0, 0, 0)
    t, holds, general = 0.0, 0, 0
    while t < t_max - 1e-12:
        x, y = np.array([z[0]]), np.array([z[1]])
        if isinstance(pursuer, Pursuer):
            u1, u2 = pursuer.controls(x, y, np.array([t]), np.array([float(speed)]))
        else:
            u1, u2 = pursuer(x, y)
        u1, u2 = float(np.nan_to_num(np.asarray(u1).ravel()[0])), float(np.nan_to_num(np.asarray(u2).ravel()[0]))
        nu, om = 0.5 * (u1 + u2), (u2 - u1) / (2 * b)
        w = evader.heading(x, y, np.array([z[2]]), np.array([t]), np.array([float(speed)]), games=g)
        wx, wy = float(np.asarray(w[0]).ravel()[0]), float(np.asarray(w[1]).ravel()[0])

        def rhs(tt, zz, nu=nu, om=om, wx=wx, wy=wy):
            sx = wx * math.sin(zz[2]) - wy * math.cos(zz[2])
            cy = wx * math.cos(zz[2]) + wy * math.sin(zz[2])
            return [om * zz[1] + speed * sx, -nu - om * zz[0] + speed * cy, om]

        z = solve_ivp(rhs, (0.0, dt), z, method="DOP853", rtol=rtol, atol=atol).y[:, -1]
        holds += 1
        general += bool(nu != 0 and om != 0)
        d = math.hypot(z[0], z[1])
        if d <= l:
            return SampledReference(t + dt * min(max((d_prev - l) / (d_prev - d if d_prev > d else 1.0), 0.0), 1.0),
                                    holds, general)
        d_prev = d
        t += dt
    return SampledReference(math.inf, holds, general)


def cross_check_sampled(params: GameParameters, pursuer, evader: Evader, x0, y0, speed: float, dt: float,
                        t_max: float, rel_tol: float = REL_TOL) -> dict:
    """Games of the sampled-data loop from ``(x0, y0)`` against :func:`reference_sampled`: per game both capture
    times and the general arcs among its holds, the largest difference, the tolerance and ``agree`` (every game:
    both captured within ``rel_tol (l/Vp + T)``, or neither by ``t_max``)."""
    t0 = time.perf_counter()
    x0, y0 = np.atleast_1d(np.asarray(x0, float)), np.atleast_1d(np.asarray(y0, float))
    play = play_sampled(params, pursuer, evader, x0, y0, speed, dt=dt, t_max=t_max)
    rows, worst, agree = [], 0.0, True
    for i in range(x0.size):
        r = reference_sampled(params, pursuer, evader, float(x0[i]), float(y0[i]), speed, dt, t_max=t_max, game=i)
        T = float(play.capture_time[i])
        if math.isfinite(T) and math.isfinite(r.capture_time):
            diff = abs(T - r.capture_time)
            ok = diff <= rel_tol * (params.l / params.Vp_max + T)
            worst = max(worst, diff)
        else:
            diff, ok = None, not (math.isfinite(T) or math.isfinite(r.capture_time))
        agree = agree and ok
        rows.append({"start": [float(x0[i]), float(y0[i])], "sampled": T, "reference": r.capture_time,
                     "difference": diff, "holds": r.holds, "general_arcs": r.general_arcs, "agrees": bool(ok)})
    return {"method": "each hold of the sampled loop integrated by scipy.integrate.solve_ivp (DOP853, rtol 1e-12, "
                      "atol 1e-13) on Eq. (1) with the heading (verify.paper.game.crosscheck.reference_sampled), capture "
                      "interpolated as the loop does", "dt": dt, "games": len(rows), "agree": bool(agree and rows),
            "general_arcs": sum(r["general_arcs"] for r in rows), "holds": sum(r["holds"] for r in rows),
            "max_difference": worst if rows else None,
            "tolerance": f"|dT| <= {rel_tol:g} (l/Vp + T)", "rel_tol": rel_tol, "tolerance_reason": SAMPLED_TOLERANCE_REASON,
            "seconds": round(time.perf_counter() - t0, 3), "rows": rows}


# ----- the comparison a claim records ------------------------------------------------------------------------------
@dataclass(frozen=True)
class Game:
    """One game a claim counts: its players, start and schedule, and what the exact simulation gave for it."""

    label: str
    pursuer: Any
    evader: Any
    x0: float
    y0: float
    schedule: Any
    capture_time: float
    ended_by: str
    x_end: float
    y_end: float
    slide_time: float = 0.0
    game: int = 0


def games_of(label: str, match, play, which) -> list[Game]:
    """The games ``which`` (indices into ``match``'s starts) of a :class:`~verify.paper.game.play.Match` and its
    :class:`~verify.paper.game.play.Play`, as :class:`Game` s."""
    X, Y = np.broadcast_arrays(np.atleast_1d(np.asarray(match.x0, float)), np.atleast_1d(np.asarray(match.y0, float)))
    X, Y = X.ravel(), Y.ravel()
    slid = play.slide_time if play.slide_time is not None else np.zeros(X.size)
    return [Game(f"{label} from ({X[i]:.6g}, {Y[i]:.6g})", match.pursuer, match.evader, float(X[i]), float(Y[i]),
                 match.speed_schedule, float(play.capture_time[i]), str(play.ended_by[i]), float(play.x_end[i]),
                 float(play.y_end[i]), float(slid[i]), int(i)) for i in np.atleast_1d(which)]


@dataclass
class CrossCheck:
    """The comparison of games with their independent integration: one row per game and the counts.

    A game ``agrees`` when both ended alike and, if captured, the capture times and points lie within the tolerance;
    ``disagrees`` when both captured beyond it (or one captured and the other ended otherwise where the reference
    finished its run); ``undecided`` when the reference stopped short (events or time ran out, undefined feedback).
    """

    rows: list = field(default_factory=list)
    rel_tol: float = REL_TOL
    seconds: float = 0.0

    @property
    def agree(self) -> int:
        """Games that agree."""
        return sum(r["verdict"] == "agrees" for r in self.rows)

    @property
    def disagree(self) -> int:
        """Games that disagree beyond the tolerance."""
        return sum(r["verdict"] == "disagrees" for r in self.rows)

    @property
    def undecided(self) -> int:
        """Games whose replay stopped short."""
        return sum(r["verdict"] == "undecided" for r in self.rows)

    @property
    def all_agree(self) -> bool:
        """Every game compared, and every one agrees."""
        return bool(self.rows) and self.agree == len(self.rows)

    @property
    def max_difference(self) -> float | None:
        """The largest capture-time difference (``None``: no game captured by both)."""
        d = [r["time_difference"] for r in self.rows if r["time_difference"] is not None]
        return max(d) if d else None

    def reference_time(self, i: int) -> float:
        """The reference's capture time of game ``i`` (``nan`` if not captured)."""
        return self.rows[i]["reference"]["capture_time"]

    def evidence(self) -> dict:
        """The record for the claim's evidence: rows, counts, the largest differences, the tolerance and its reason."""
        md = [r["point_difference"] for r in self.rows if r["point_difference"] is not None]
        return {"method": "scipy.integrate.solve_ivp (DOP853, rtol 1e-12, atol 1e-13) on Eq. (1) with the heading, "
                          "both strategies evaluated pointwise, events for control changes and capture, the sliding "
                          "along the y-axis as Filippov's motion on the axis (verify.paper.game.crosscheck)",
                "games": len(self.rows), "agree": self.agree, "disagree": self.disagree, "undecided": self.undecided,
                "max_time_difference": self.max_difference, "max_point_difference": max(md) if md else None,
                "tolerance": f"|dT| <= {self.rel_tol:g} (l/Vp + J), |dq| <= {self.rel_tol:g} (l + Vp J)",
                "tolerance_reason": TOLERANCE_REASON, "seconds": round(self.seconds, 3), "rows": self.rows}

    def summary(self) -> str:
        """One line for a method's detail."""
        md = self.max_difference
        sl = sum(1 for r in self.rows if r["exact"]["slide_time"] > 0)
        return (f"solve_ivp replays {len(self.rows)} game(s): {self.agree} agree"
                + (f", {self.disagree} disagree" if self.disagree else "")
                + (f", {self.undecided} undecided (the reference stopped short)" if self.undecided else "")
                + (f"; largest capture-time difference {md:.2g}" if md is not None else "")
                + f" (tolerance {self.rel_tol:g} (l/Vp + J))"
                + (f"; {sl} of them slide along the y-axis" if sl else ""))


def cross_check(params: GameParameters, games, rel_tol: float = REL_TOL, t_max: float | None = None) -> CrossCheck:
    """Replay ``games`` (:class:`Game` s) with :func:`reference_play` and compare (:class:`CrossCheck`).

    ``t_max`` defaults per game to ``1.5 J + 2 l / Vp`` where the exact run was captured (else 60)."""
    t0 = time.perf_counter()
    out = CrossCheck(rel_tol=rel_tol)
    scale_t, scale_q = params.l / params.Vp_max, params.l
    for gm in games:
        J = gm.capture_time
        tm = t_max if t_max is not None else (1.5 * J + 2 * scale_t if math.isfinite(J) else 60.0)
        r = reference_play(params, gm.pursuer, gm.evader, gm.x0, gm.y0, schedule=gm.schedule, t_max=tm, game=gm.game)
        dt_ = dq = None
        if gm.ended_by == "captured" and r.ended_by == "captured":
            dt_ = abs(r.capture_time - J)
            dq = math.hypot(r.x_end - gm.x_end, r.y_end - gm.y_end)
            ok = dt_ <= rel_tol * (scale_t + J) and dq <= rel_tol * (scale_q + params.Vp_max * J)
            verdict = "agrees" if ok else "disagrees"
        elif r.ended_by in ("max_events", "undefined") or (r.ended_by == "t_max" and gm.ended_by != "captured"):
            verdict = "undecided"
        elif r.ended_by == gm.ended_by:
            verdict = "agrees"
        else:
            verdict = "disagrees"
        out.rows.append({"game": gm.label, "start": [gm.x0, gm.y0], "verdict": verdict,
                         "exact": {"capture_time": J, "ended_by": gm.ended_by, "end": [gm.x_end, gm.y_end],
                                   "slide_time": gm.slide_time},
                         "reference": {"capture_time": r.capture_time, "ended_by": r.ended_by, "end": [r.x_end, r.y_end],
                                       "slide_time": r.slide_time, "phases": r.events, "evaluations": r.evaluations},
                         "time_difference": dt_, "point_difference": dq})
    out.seconds = time.perf_counter() - t0
    return out
