"""The game's value as the toolkit knows it: the paper's synthesis where the HJI solution confirms it, the
converged HJI value with its error bar where it does not (issue 10, item 4).

No exact construction replaces the synthesis on the US and in Region III (the structure the HJI field
shows there is recorded by :func:`control_structure`), so the reference there is the level-set value of
:mod:`.hji`, Richardson-extrapolated over three grids, with its error bar. Per synthesis family
(:data:`~verify.paper.game.Synthesis.REGION_NAMES`) :func:`compare_families` decides whether the synthesis
is confirmed (``agrees``), contradicted (``disagrees``: beyond three error bars in the asymptotic
range) or neither (``undecided``); :class:`ValueReference` takes the synthesis only where it is confirmed.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from verify.paper.params import GameParameters
from verify.paper.game import hji
from verify.paper.game.synthesis import Synthesis

__all__ = ["ValueReference", "ReferenceValues", "hji_states", "compare_families", "control_structure", "ridge_slopes",
           "ridge_has_corner", "RESOLUTION", "FAMILY_NAMES"]

FAMILY_NAMES = Synthesis.REGION_NAMES

#: the finest relative difference the comparison claims to resolve: a family agrees only where its median HJI error bar
#: is at most this fraction of its median value (a gap inside a wide error bar is no evidence of agreement)
RESOLUTION = 0.02


def hji_states(params: GameParameters, speed: float, step: float) -> tuple[np.ndarray, np.ndarray]:
    """A lattice of quadrant I inside the HJI state box (:func:`~verify.paper.game.hji.reference_domain`), outside the disc,
    plus a column on the y-axis and one beside it (``x = 0.03 l``); ``step`` in units of ``l``. Shapes ``(n,)``."""
    l = params.l
    _, _, x_s, y_s, _ = hji.reference_domain(params, speed)
    g = np.arange(step / 2, x_s + 1e-9, step) * l
    h = np.arange(step / 2, y_s + 1e-9, step) * l
    X, Y = np.meshgrid(g, h, indexing="ij")
    ya = np.arange(1.1 * l, y_s + 1e-9, step / 2 * l)
    x = np.concatenate([X.ravel(), np.zeros_like(ya), np.full_like(ya, 0.03 * l)])
    y = np.concatenate([Y.ravel(), ya, ya])
    keep = np.hypot(x, y) > 1.05 * l
    return x[keep], y[keep]


def compare_families(E: hji.Extrapolated, V: np.ndarray, family: np.ndarray, x, y, tol: float = 1e-6) -> dict:
    """Per synthesis family: per-grid and extrapolated gaps (HJI minus synthesis, signed), agreement counts, the
    disagreeing states (``below``: how many of them have the HJI value below the synthesis). ``tol`` is the
    synthesis's own accuracy, added to the error bar.

    Verdicts: ``disagrees`` if a state of the asymptotic range lies beyond three error bars; ``agrees`` if two thirds
    of the states lie within one and the error bars resolve :data:`RESOLUTION`; otherwise ``undecided``."""
    out = {}
    gaps_grid = E.values - V[None, :]
    usable = E.reached & np.isfinite(V)
    value, err, orders = hji.group_extrapolation(E, family)
    gap = value - V
    err = err + tol
    for code in sorted(set(int(c) for c in family[usable])):
        if code <= 0:
            continue
        m = usable & (family == code)
        idx = np.flatnonzero(m)
        z = np.abs(gap[m]) / err[m]
        agree = z <= 1
        beyond = (z > 3) & E.monotone[m]
        rows = sorted(({"x": float(x[i]), "y": float(y[i]), "synthesis": float(V[i]), "hji": float(value[i]),
                        "gap": float(gap[i]), "error": float(err[i]), "pointwise_order": float(E.order[i])}
                       for i, b in zip(idx, beyond) if b), key=lambda r: -abs(r["gap"]) / r["error"])
        resolved = bool(np.median(err[m]) <= RESOLUTION * np.median(V[m]))
        out[FAMILY_NAMES[code]] = {
            "code": code,
            "n": int(m.sum()),
            "per_grid": [{"h": None, "median_gap": float(np.median(g[m])), "worst_gap": float(g[m][np.argmax(np.abs(g[m]))])}
                         for g in gaps_grid],
            "extrapolated_median_gap": float(np.median(gap[m])),
            "extrapolated_worst_gap": float(gap[m][np.argmax(np.abs(gap[m]))]),
            "median_error": float(np.median(err[m])),
            "median_order": orders.get(code),
            "monotone": int(E.monotone[m].sum()),
            "agree": int(agree.sum()), "undecided": int((~agree & ~beyond).sum()), "disagree": int(beyond.sum()),
            # of those beyond three error bars, the states where the HJI value lies below the synthesis
            "below": int((beyond & (gap[m] < 0)).sum()),
            "disagreeing_states": rows[:12],
            "resolved": resolved,
            "verdict": ("disagrees" if beyond.any() else
                        "agrees" if agree.mean() >= 2 / 3 and resolved else "undecided"),
        }
    return out


@dataclass(frozen=True)
class ReferenceValues:
    """The reference at states (each array of the states' shape).

    ``V``: the value; ``error``: its error bar (the synthesis's accuracy where it is confirmed, the HJI error bar
    elsewhere); ``source``: 1 = the confirmed synthesis, 2 = the HJI value, 0 = none (outside the HJI box or not
    reached within its horizon); ``family``: the synthesis family; ``synthesis``, ``hji``, ``hji_error``: both sides.
    """

    V: np.ndarray
    error: np.ndarray
    source: np.ndarray
    family: np.ndarray
    synthesis: np.ndarray
    hji: np.ndarray
    hji_error: np.ndarray

    SOURCES = {0: "none", 1: "synthesis (confirmed)", 2: "HJI"}


@dataclass(frozen=True)
class ValueReference:
    """The value of the game at one speed: :class:`Synthesis` on the families the HJI field confirms, the extrapolated
    HJI value elsewhere (Eq. (8)'s value, solved independently of the paper's construction).

    Build with :meth:`from_fields` (three nested grids of :func:`~verify.paper.game.hji.grid_sequence`) or :meth:`solve`.
    """

    params: GameParameters
    speed: float
    fields: tuple
    families: dict = field(repr=False)     # compare_families' output, by family name
    orders: dict = field(repr=False)       # {family code: observed order used for the error bars}
    tol: float = 1e-6                      # the synthesis's own accuracy

    @classmethod
    def from_fields(cls, params: GameParameters, speed: float, fields, step: float = 0.25) -> "ValueReference":
        """Compare the synthesis with ``fields`` on :func:`hji_states` (``step`` in units of ``l``)."""
        x, y = hji_states(params, speed, step)
        F = Synthesis.from_params(params, speed=speed).value(x, y)
        E = hji.extrapolate(fields, x, y)
        fams = compare_families(E, F.V, F.family, x, y)
        orders = {f["code"]: f["median_order"] for f in fams.values() if f["median_order"] is not None}
        return cls(params, float(speed), tuple(fields), fams, orders)

    @classmethod
    def solve(cls, params: GameParameters, speed: float, depth: str = "default", progress: bool = True,
              step: float | None = None) -> "ValueReference":
        """Solve (or load from the cache) the grids a run of ``depth`` uses at ``speed``
        (:func:`~verify.paper.game.hji.reference_depth`) and build the reference."""
        fields = hji.solve_sequence(params, speed, hji.reference_depth(params, speed, depth), progress=progress)
        return cls.from_fields(params, speed, fields, step if step is not None else (0.5 if depth == "quick" else 0.25))

    @property
    def confirmed(self) -> frozenset[int]:
        """Codes of the families whose synthesis the HJI value confirms."""
        return frozenset(f["code"] for f in self.families.values() if f["verdict"] == "agrees")

    @property
    def verdicts(self) -> dict[str, str]:
        """``{family name: agrees | disagrees | undecided}``."""
        return {k: f["verdict"] for k, f in self.families.items()}

    def value(self, x, y) -> ReferenceValues:
        """The reference at states ``(x, y)`` (any shape; the quarter-plane field is mirrored to all quadrants)."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        shape = x.shape
        x, y = x.ravel(), y.ravel()
        F = Synthesis.from_params(self.params, speed=self.speed).value(x, y)
        E = hji.extrapolate(self.fields, x, y)
        hv, he, _ = hji.group_extrapolation(E, F.family, self.orders)
        use_syn = np.isin(F.family, list(self.confirmed)) & np.isfinite(F.V) & np.isfinite(hv)
        use_hji = ~use_syn & np.isfinite(hv)
        V = np.where(use_syn, F.V, np.where(use_hji, hv, np.nan))
        err = np.where(use_syn, self.tol, np.where(use_hji, he + self.tol, np.nan))
        src = np.where(use_syn, 1, np.where(use_hji, 2, 0))
        r = lambda a: np.asarray(a).reshape(shape)   # noqa: E731
        return ReferenceValues(r(V), r(err), r(src), r(F.family), r(F.V), r(hv), r(he))


def control_structure(field_: hji.CaptureTimeField, x, y, zero_tol: float = 0.05) -> dict:
    """The HJI-optimal play at states ``(x, y)`` (shape ``(n,)``), read from ``grad T`` (Eq. (8)).

    Returns the counts of the pursuer's wheel patterns (``straight`` ``(+,+)``, ``back`` ``(-,-)``, rotations
    ``(-,+)``/``(+,-)``), the states where a switching function is within ``zero_tol`` of zero relative to
    ``|grad T| max(|q|, b)`` (candidates for a singular arc or a switching surface), and the evader's heading
    relative to the radial direction (``0`` = running straight away, the paper's US claim), in degrees.
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    u1, u2 = field_.pursuer_controls(x, y)
    s1, s2 = field_.switching_functions(x, y)
    Vx, Vy = field_.gradient(x, y)
    scale = np.hypot(Vx, Vy) * np.maximum(np.hypot(x, y), field_.spec.b)
    with np.errstate(invalid="ignore", divide="ignore"):
        z1, z2 = np.abs(s1) / scale, np.abs(s2) / scale
    ok = np.isfinite(u1) & np.isfinite(u2)
    pattern = np.select([~ok, (u1 == 0) | (u2 == 0), (u1 > 0) & (u2 > 0), (u1 < 0) & (u2 < 0), u1 < u2],
                        ["none", "singular (sigma = 0)", "straight", "back", "rotate (-,+)"], "rotate (+,-)")
    ex, ey = field_.evader_direction(x, y)
    radial = np.arctan2(x, y)                      # heading measured from the +y axis, as v2
    heading = np.arctan2(ex, ey)
    rel = np.degrees(np.angle(np.exp(1j * (heading - radial))))
    near_zero = ok & ((z1 < zero_tol) | (z2 < zero_tol))
    counts = {k: int(v) for k, v in zip(*np.unique(pattern, return_counts=True))}
    fin = np.isfinite(rel)
    return {"states": int(x.size), "wheel_patterns": counts, "switching_function_near_zero": int(near_zero.sum()),
            "zero_tol": zero_tol,
            "evader_heading_from_radial_deg": {
                "median_abs": float(np.median(np.abs(rel[fin]))) if fin.any() else None,
                "max_abs": float(np.max(np.abs(rel[fin]))) if fin.any() else None}}


def ridge_slopes(fields, x0: float, offsets) -> tuple[np.ndarray, np.ndarray] | None:
    """One-sided slopes ``(T(x0, 0) - T(x0, d)) / d`` across the x-axis (the DS) at each offset ``d`` (shape ``(k,)``),
    Richardson-extrapolated over three nested grids at first order, with their GCI errors; ``None`` where a grid did not
    reach a state. A corner of ``T`` on the axis keeps the slope as ``d`` shrinks; a smooth ridge (``T_y = 0``) loses it
    linearly."""
    d = np.asarray(offsets, float)
    E = hji.extrapolate(fields, np.full(d.size + 1, float(x0)), np.concatenate([[0.0], d]))
    if not E.reached.all():
        return None
    drop, err = hji.richardson(E.values[:, :1] - E.values[:, 1:], 1.0)
    return drop / d, err / d


def ridge_has_corner(slopes: np.ndarray, errors: np.ndarray) -> bool:
    """A corner: the slope at the smallest offset is positive beyond three error bars and at least 3/4 of the slope at
    twice that offset (a smooth ridge gives 1/2: its drop is quadratic in ``d``). ``slopes`` for offsets ``d, 2d``."""
    return bool(slopes[0] > 3 * errors[0] and slopes[0] > 0.75 * slopes[1])
