"""Two-sided bounds on the game's value and the structure of optimal play beside the US (issue 10, items 3-4).

The paper's synthesis (Sec. 4, Table 1) is not the value on and beside the y-axis beyond ``y_c``: these are the
computations that bracket the true value there and elsewhere, shared by ``value-hji``, ``value-bounds``,
``universal-surface-corrected`` and ``proposition-1-corrected``:

* :func:`value_bracket`: a lower bound (the evader commits to its best straight line of Eq. (1) against the pursuer's
  best reply), the HJI value of :mod:`.hji` with its error bar, and an upper estimate (sampled-data pursuer feedbacks
  against the strongest evaders searched), at the states of :func:`bounds_states`;
* :func:`axis_structure`: the evader's optimal heading beside the US from the HJI gradient against its best straight
  line (radial flight, Table 1's US, refuted), and the band where the HJI pursuer drives straight;
* :func:`lattice_step`: the step of the lattice of :func:`~verify.paper.game.reference.hji_states` these are read on.
"""
from __future__ import annotations

import math

import numpy as np

from verify.core.coverage import circle_arc
from verify.paper.game import hji
from verify.paper.game.reference import FAMILY_NAMES
from verify.paper.game.play import Match, play_sampled_matches, reduced_evader, rotation_limited_hold, straight_evader
from verify.paper.game.strategies import BandedPartitionStrategy, EvaderStrategy, PursuitStrategy
from verify.paper.game.surfaces import SingularSurfaces
from verify.paper.game.synthesis import Synthesis
from verify.paper.game.tracking import TrackingPursuer
from verify.paper.ocp import best_reply_scan, best_straight_line, general_min_time
from verify.paper.params import GameParameters

__all__ = ["value_bracket", "refine_upper", "search_coverage", "bounds_states", "axis_structure", "lattice_step", "HOLD", "HEADINGS", "LATTICE_STEP"]

#: per run depth: the sampled-data hold of the upper bound's feedbacks before the rotation limit (a rotating pursuer
#: turns at most 0.1 rad per hold)
HOLD = {"quick": 0.02, "default": 0.01, "thorough": 0.005}

#: per run depth: the size of the fan of straight-line evaders searched against each feedback
HEADINGS = {"quick": 8, "default": 12, "thorough": 32}

#: per run depth: the step (in ``l``) of the HJI lattice (the thorough depth refines the HJI grids instead,
#: ``hji.DEPTHS``; the catalogue's thorough expectation of ``value-hji`` was measured on this lattice)
LATTICE_STEP = {"quick": 0.5, "default": 0.25, "thorough": 0.25}


def lattice_step(depth: str) -> float:
    """The step (in ``l``) of the lattice of states ``value-hji`` compares on and ``value-bounds`` reads orders on, at
    run ``depth`` (:data:`LATTICE_STEP`)."""
    return LATTICE_STEP[depth]


def axis_structure(p: GameParameters, speed: float, fields, fractions=(1.1, 1.3, 1.5, 1.7)) -> dict:
    """Optimal play beside the US (issue 10, item 4): the HJI evader's heading at the y-axis against the heading of the
    evader's best straight line from the axis, and the width of the band where the HJI pursuer drives straight.

    The HJI heading ``atan2(T_x, T_y)`` is read on the finest grid at ``x = d, 2d, 3d`` (``d = max(0.1 l, 4 h)``, beyond
    the grid's straight band around the axis) and extrapolated linearly to ``x = 0+``; its error is the quadratic
    correction plus the change from the next coarser grid. Radial flight is refuted where that heading exceeds three
    of its error bars; independently, the best straight line from the axis must beat the radial line. The two
    headings' difference is reported, not judged (the line's value is flat at its maximum, so its heading is
    ill-conditioned).
    """
    l = p.l
    y_c = SingularSurfaces.from_params(p, speed).y_c
    _, _, _, y_s, _ = hji.reference_domain(p, speed)
    fine, mid = fields[-1], fields[-2]
    d = max(0.1 * l, 4 * fine.spec.h)
    rows = []
    for f in fractions:
        y0 = f * y_c
        if not (1.05 * l < y0 <= y_s):
            continue
        xs = np.array([d, 2 * d, 3 * d])
        heads = []
        for fld in (fine, mid):
            ex, ey = fld.evader_direction(xs, np.full(3, y0))
            heads.append(np.degrees(np.arctan2(ex, ey)))
        h1, h2, h3 = heads[0]
        lin, quad = 2 * h1 - h2, 3 * h1 - 3 * h2 + h3
        err = abs(lin - quad) + float(np.max(np.abs(heads[0] - heads[1])))
        v_line, a_line = best_straight_line(p, 0.0, y0, speed)
        v_radial = best_reply_scan(p, 0.0, y0, 0.0, speed, t_hi=v_line + 1.0, n=1001)
        u1, u2 = fine.pursuer_controls(np.linspace(0, 4 * d, 161), np.full(161, y0))
        straight = (u1 > 0) & (u2 > 0)
        band = float(np.linspace(0, 4 * d, 161)[np.argmin(straight)]) if not straight.all() else None
        rows.append({"y": y0, "y_over_y_c": f, "hji_heading_deg": float(lin), "hji_heading_error_deg": float(err),
                     "line_heading_deg": abs(math.degrees(a_line)), "line_value": v_line, "radial_line_value": v_radial,
                     "straight_band_half_width": band, "h": fine.spec.h})
    # radial flight (the paper's US) is refuted by the HJI heading beyond three of its error bars, the rule of value-hji
    # rows where a grid did not reach the offsets (nan) are reported, not counted
    decided = [r for r in rows if np.isfinite(r["hji_heading_deg"]) and np.isfinite(r["hji_heading_error_deg"])]
    return {"rows": rows, "offset": d, "decided_rows": len(decided),
            "oblique": bool(decided) and all(r["hji_heading_deg"] > 3 * r["hji_heading_error_deg"] for r in decided),
            "line_oblique": bool(rows) and all(r["line_value"] > r["radial_line_value"] + 1e-9 for r in rows),
            "max_heading_difference_deg": max((abs(r["hji_heading_deg"] - r["line_heading_deg"]) for r in decided),
                                              default=float("nan"))}


def bounds_states(p: GameParameters, speed: float, lattice: tuple[np.ndarray, np.ndarray], family: np.ndarray,
                  reached: np.ndarray, rng, per_region: int) -> list[tuple[str, float, float]]:
    """States ``(kind, x, y)`` where the value is bracketed at one speed: on the y-axis below and above ``y_c``, beside
    it, in Regions I, II and III (``per_region`` each, drawn by ``rng`` from the HJI ``lattice`` with its synthesis
    ``family`` where all three grids ``reached`` them, ``x > 0.2 l``), and beside the DS."""
    l = p.l
    y_c = SingularSurfaces.from_params(p, speed).y_c
    _, _, _, y_s, _ = hji.reference_domain(p, speed)
    out = []
    for f in (0.7, 0.8, 0.9, 1.1, 1.2, 1.3, 1.4, 1.5):
        if 1.05 * l < f * y_c <= y_s:
            out.append(("axis below y_c" if f < 1 else "axis above y_c", 0.0, f * y_c))
    for f in (1.1, 1.3, 1.5):
        if f * y_c <= y_s:
            out.append(("beside axis", 0.1 * l, f * y_c))
    x, y = lattice
    for code, name in ((1, "I"), (3, "II"), (5, "III")):
        idx = np.flatnonzero((family == code) & reached & (x > 0.2 * l))
        for i in rng.choice(idx, size=min(per_region, idx.size), replace=False):
            out.append((name, float(x[i]), float(y[i])))
    for xx in (1.5, 1.75, 2.0):
        out.append(("beside DS", xx * l, 0.05 * l))
    return out


def search_coverage(infos, which: str) -> dict:
    """What the searches of :func:`value_bracket` runs (their ``info`` dicts) covered, the narrowest over them:
    ``which`` ``"fan"``: the upper bound's fan of straight-line evaders (``fan headings``, ``fan arc``); ``"line"``:
    the lower bound's heading scan (``line headings``, ``line arc``), each measured from the headings searched."""
    infos = list(infos)
    if which == "fan":
        return {"fan headings": min(i["straight_line_headings"] for i in infos), "fan arc": min(i["fan_arc"] for i in infos)}
    return {"line headings": min(i["line_headings"] for i in infos), "line arc": min(i["line_arc"] for i in infos)}


def value_bracket(p: GameParameters, speed: float, fields, states, orders: dict, depth: str, general: bool,
                  hold: float | None = None, t_max: float | None = None) -> tuple[list[dict], dict]:
    """The value bracketed at ``states`` (``(kind, x, y)``, as from :func:`bounds_states`) at one evader ``speed``.

    Lower: the evader's best committed straight line against the pursuer's best rotate-then-straight reply
    (:func:`~verify.paper.ocp.best_straight_line`; with ``general``, on and beside the axis the smaller of that and the
    unstructured multiple-shooting reply). HJI: the value extrapolated over the three ``fields`` with the lattice's
    family ``orders`` (:func:`~verify.paper.game.hji.group_extrapolation`). Upper: four sampled-data pursuer feedbacks
    (the HJI gradient's wheels, ``Pi_P(V)`` with a band on the US, the pursuit law, the tracking pursuer), each against the strongest evader
    found (the HJI evader, ``Gamma_P(V)``, the lower bound's line, a fan of straight lines); the best guarantee.

    ``depth`` picks the sampled-data hold (:data:`HOLD`, cut by
    :func:`~verify.paper.game.play.rotation_limited_hold`) and the fan (:data:`HEADINGS`); ``hold`` overrides the
    depth's hold (a refinement where it cannot resolve the upper bound), ``t_max`` the plays' horizon (default 1.5 times
    the HJI's). Returns the rows (one per state) and the run's
    settings (``dt``, ``t_max``, the fan's size, the pursuers that captured from every state).
    """
    xs = np.array([s[1] for s in states])
    ys = np.array([s[2] for s in states])
    F = Synthesis.from_params(p, speed=speed).value(xs, ys)
    hv, he, _ = hji.group_extrapolation(hji.extrapolate(fields, xs, ys), F.family, orders)
    # lower: the evader's best committed line against the pursuer's best rotate-then-straight reply; on and beside
    # the axis the general multiple-shooting reply (no assumed structure) must not beat it
    lower, alphas, gen, scans = [], [], [], []
    for (kind, x0, y0) in states:
        scans.append({})
        v, a = best_straight_line(p, x0, y0, speed, scan=scans[-1])
        g = None
        if general and kind.startswith(("axis", "beside axis")):
            sol = general_min_time(p, x0, y0, a, speed, N=40)
            g = sol.T if sol.converged and np.isfinite(sol.T) else None
        lower.append(min(v, g) if g is not None else v)
        alphas.append((v, a))
        gen.append(g)
    structured = np.array([v for v, _ in alphas])
    alphas = [a for _, a in alphas]
    lower = np.array(lower)
    fine = fields[-1]
    banded = BandedPartitionStrategy(p, speed, band=0.05 * p.l)
    # the run depth's hold, short enough that a rotating pursuer turns at most 0.1 rad per hold (b = 0.05 l needs 0.005)
    dt = rotation_limited_hold(p, hold if hold is not None else HOLD[depth])
    # the tracking pursuer (rotate-then-track as a feedback) too: on the axis the HJI gradient's own sampled turn
    # chatters where its grid resolves the corner sharply and the robot is narrow (edge sets p03, p07)
    pursuers = [hji.HJIPursuer(fine, banded), banded, PursuitStrategy(p), TrackingPursuer.for_hold(p, speed, dt)]
    t_max = 1.5 * fine.spec.horizon if t_max is None else t_max
    headings = np.linspace(0, 2 * np.pi, HEADINGS[depth], endpoint=False)
    evaders = {"HJI evader": reduced_evader(fine.evader_direction),
               "synthesis evader Gamma_P": reduced_evader(EvaderStrategy(p, speed).direction),
               "best straight line": straight_evader(np.pi / 2 - np.array(alphas))}
    n = xs.size
    rep_x, rep_y = np.repeat(xs, headings.size), np.repeat(ys, headings.size)
    lines = straight_evader(np.tile(headings, n))
    # every pursuer against every evader in one lockstep loop (each player called once per hold on all its games)
    matches = []
    for pursuer in pursuers:
        controls = pursuer.controls   # one bound method per pursuer: its games are evaluated together
        matches += [Match(controls, ev, xs, ys) for ev in evaders.values()] + [Match(controls, lines, rep_x, rep_y)]
    plays = iter(play_sampled_matches(p, matches, speed, dt=dt, t_max=t_max))
    guarantees, worst_of = [], []
    for pursuer in pursuers:
        times = {name: next(plays).capture_time for name in evaders}
        times[f"{headings.size} straight lines"] = next(plays).capture_time.reshape(n, headings.size).max(axis=1)
        stack = np.stack(list(times.values()))
        guarantees.append(stack.max(axis=0))
        worst_of.append([f"{pursuer.name()} vs {list(times)[k]}" for k in np.argmax(stack, axis=0)])
    G = np.stack(guarantees)
    best_p = np.argmin(G, axis=0)
    upper = G[best_p, np.arange(n)]
    worst = [worst_of[k][i] for i, k in enumerate(best_p)]
    rows = []
    for i, (kind, x0, y0) in enumerate(states):
        rows.append({"x": x0, "y": y0, "speed": speed, "kind": kind, "lower": float(lower[i]),
                     "upper": float(upper[i]) if np.isfinite(upper[i]) else None,
                     "hji": float(hv[i]) if np.isfinite(hv[i]) else None,
                     "hji_error": float(he[i]) if np.isfinite(he[i]) else None,
                     "synthesis": float(F.V[i]), "family": FAMILY_NAMES[int(F.family[i])],
                     "lower_alpha": alphas[i], "lower_structured": float(structured[i]), "lower_general_ocp": gen[i],
                     "upper_worst_evader": worst[i],
                     # CLAIMS.md: each side says whether it is rigorous; both are sampled here (the lower bound the
                     # OCP's best committed line, the upper the worst evader class searched): no side is certified yet
                     "lower_rigorous": False, "upper_rigorous": False,
                     "guarantee_by_pursuer": {pu.name(): float(G[k, i]) if np.isfinite(G[k, i]) else None
                                              for k, pu in enumerate(pursuers)}})
    scans = [sc for sc in scans if sc]   # the states outside the capture disc: their line scans
    return rows, {"dt": dt, "t_max": t_max, "straight_line_headings": int(headings.size),
                  # what the searches covered, measured: the fan's arc, the narrowest heading scan of the lower bound
                  "fan_arc": circle_arc(headings), "line_headings": min((sc["headings"] for sc in scans), default=0),
                  "line_arc": min((sc["arc"] for sc in scans), default=0.0),
                  "pursuers_capturing_from_every_state": [pu.name() for k, pu in enumerate(pursuers)
                                                          if np.all(np.isfinite(G[k]))]}


def refine_upper(p: GameParameters, speed: float, fields, orders: dict, depth: str, rows: list, dt: float,
                 resolved, halvings: int = 2, t_max: float | None = None) -> dict:
    """Replay :func:`value_bracket`'s sampled upper side, with the hold halved up to ``halvings`` times, at the
    ``rows`` (its own, changed in place) where ``resolved(row, upper, dt)`` is false: a sampled pursuer's lateness, or
    a stall, shrinks with its hold where it is a sampling effect (a slim closing rate against the tracking band).
    A replayed row keeps the finest replay's ``upper`` and its hold (``upper_hold``); ``t_max`` is the replays' horizon
    (default :func:`value_bracket`'s).

    Returns
    -------
    dict
        ``id(row) -> [(hold, upper), ...]``, one entry per replay of that row.
    """
    late = [r for r in rows if not resolved(r, r["upper"], dt)]
    history = {id(r): [] for r in late}
    hold = dt
    for _ in range(halvings):
        if not late:
            break
        hold /= 2
        again, info = value_bracket(p, speed, fields, [(r["kind"], r["x"], r["y"]) for r in late], orders, depth,
                                    general=False, hold=hold, t_max=t_max)
        still = []
        for r, b in zip(late, again):
            r["upper"], r["upper_hold"] = b["upper"], info["dt"]
            history[id(r)].append((info["dt"], b["upper"]))
            if not resolved(r, b["upper"], info["dt"]):
                still.append(r)
        late = still
    return history
