"""Figures drawn from the derivations and the checks' results.

Each ``*_figure`` function takes its inputs and returns a :class:`matplotlib.figure.Figure`; it never
touches the filesystem. The inputs are the :class:`~verify.paper.params.GameParameters` (plus an ``extent``
or a few drawing options) and, where a figure draws data a check computed, one small frozen dataclass
defined here that names that data and states its shapes (:class:`PhaseDiagram`, :class:`OcpTrajectories`,
:class:`Theorem1Plays`, :class:`OmegaMaps`, :class:`CycleDrawing`, :class:`RobustnessCurves`,
:class:`HjiFields`, :class:`AxisBounds`). The caller saves the figure under a name of its choosing,
in a check with ``ctx.save_figure(fig, name)`` (:meth:`verify.core.Context.save_figure`), which
calls :func:`save`, the one place that writes ``name.pdf`` (for the report) and ``name.png`` and closes
the figure. Nothing here re-derives a formula: the curves are the SymPy results of :mod:`derivations`,
lambdified.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import sympy as sp  # noqa: E402

from derivations.camera import radial_map, xi_unit  # noqa: E402
from derivations.paths import barrier, retro_path, transition_surface  # noqa: E402
from derivations.quartic import eliminate_s  # noqa: E402
from derivations.symbols import Ve, Vp, b, l, psi, r, rho_v, s, tau, x, y, z0  # noqa: E402
from verify.paper.params import GameParameters  # noqa: E402

# The report includes every figure at the text width (6.5 in): figures are drawn at that width, so that the fonts
# below are their printed sizes (>= 8 pt); dense meshes are rasterized, everything else stays vector.
WIDTH = 6.5
matplotlib.rcParams.update({"font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "xtick.labelsize": 8,
                            "ytick.labelsize": 8, "legend.fontsize": 8, "figure.titlesize": 9,
                            "legend.frameon": False, "pdf.fonttype": 42})

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from verify.paper.game.hji import CaptureTimeField
    from verify.paper.game.play import Trajectory
    from verify.paper.image.projection import UnifiedCamera

__all__ = ["PhaseDiagram", "OcpTrajectories", "Theorem1Plays", "OmegaMaps", "CycleDrawing", "RobustnessCurves",
           "HjiFields", "AxisBounds", "singular_surfaces_figure", "radial_map_figure", "phase_diagram_figure", "partition_figure",
           "two_partitions_figure", "fig10_roots_figure", "regions_figure", "value_function_figure",
           "ocp_trajectories_figure", "theorem1_figure", "omega_map_figure", "lemma2_cycle_figure",
           "fig8_mirror_projection_figure", "image_partition_figure", "image_robustness_figure", "hji_gap_figure",
           "hji_controls_figure", "value_bounds_axis_figure", "AtlasMap", "atlas_map_figure"]


# ----- the data a figure draws ----------------------------------------------------------------------

_Curve = tuple  # (x, y, label): two 1-D arrays of reduced coordinates of the same length, and a legend label


@dataclass(frozen=True)
class PhaseDiagram:
    """Where the barrier closes over a grid of ratios (Theorem 4 / Lemma 7), for :func:`phase_diagram_figure`.

    Parameters
    ----------
    rho_v, rho_d : numpy.ndarray
        Meshgrids of one shape ``(m, n)``: ``rho_v = Ve_max / Vp_max`` and ``rho_d = b / l`` at each node.
    closes : numpy.ndarray
        Booleans of the same shape: ``True`` where the barrier closes (reaches the y-axis) at that node.
    """

    rho_v: np.ndarray
    rho_d: np.ndarray
    closes: np.ndarray


@dataclass(frozen=True)
class OcpTrajectories:
    """Minimum-time trajectories of the optimal-control solver in the reduced space, for :func:`ocp_trajectories_figure`.

    Parameters
    ----------
    paths : sequence of (numpy.ndarray, numpy.ndarray, str)
        One ``(x, y, label)`` per solve: 1-D arrays of the reduced coordinates along it, of one length, the
        first entry the start (marked with a dot); the label is not drawn.
    """

    paths: Sequence[_Curve]


@dataclass(frozen=True)
class Theorem1Plays:
    """The two plays of Fig. 5, from ``q1`` against ``Gamma_P(Ve)``, for :func:`theorem1_figure`.

    Parameters
    ----------
    pi_ve, pi_vmax : verify.paper.game.play.Trajectory
        The plays of ``Pi_P(Ve)`` and of ``Pi_P(Ve_max)``; each ``arrays()`` gives 1-D arrays of one length
        (``t``, the reduced ``x, y``, the realistic ``Px, Py, Ex, Ey``), the last entry at capture.
    """

    pi_ve: Trajectory
    pi_vmax: Trajectory


@dataclass(frozen=True)
class OmegaMaps:
    """The time ``Pi_P(Ve)`` saves over ``Pi_P(Ve_max)`` on ``R_S' - R_S``, per speed, for :func:`omega_map_figure`.

    Parameters
    ----------
    maps : sequence of (float, numpy.ndarray)
        One ``(Ve, saved)`` per panel: ``saved`` of shape ``(n, n)`` on cell centres of ``[0, extent]^2`` (quadrant I,
        row index ``y``, column index ``x``), ``nan`` outside ``R_S' - R_S`` and 0 where nothing is saved.
    extent : float
        The side of that square, in the units of the parameters.
    """

    maps: Sequence[tuple[float, np.ndarray]]
    extent: float


@dataclass(frozen=True)
class CycleDrawing:
    """The Lemma 2 cycle and the plays around it, for :func:`lemma2_cycle_figure`.

    Parameters
    ----------
    c2, c1 : (numpy.ndarray, numpy.ndarray)
        Reduced ``(x, y)`` of the cycle's arcs: C2 (rotate in place, evader at ``Ve_max``) from ``q`` to ``q2``, then
        C1 (straight, evader at ``Ve``) back to ``q``; 1-D arrays, each pair of one length.
    q, q2 : (float, float)
        The cycle's corners in the reduced space.
    capture : (numpy.ndarray, numpy.ndarray)
        Reduced ``(x, y)`` of ``Pi_P(Ve_max)`` against the same evader from ``q`` until capture.
    realistic : mapping of str to numpy.ndarray
        ``Px, Py, Ex, Ey``: 1-D arrays of one length, both players in the plane over some periods of the cycle.
    realistic_title : str
        The title of the realistic-space panel.
    others : sequence of (numpy.ndarray, numpy.ndarray, str)
        More closed orbits ``(x, y, label)`` for the first panel.
    """

    c2: tuple[np.ndarray, np.ndarray]
    c1: tuple[np.ndarray, np.ndarray]
    q: tuple[float, float]
    q2: tuple[float, float]
    capture: tuple[np.ndarray, np.ndarray]
    realistic: Mapping[str, np.ndarray]
    realistic_title: str = "realistic space"
    others: Sequence[_Curve] = ()


@dataclass(frozen=True)
class RobustnessCurves:
    """The image law under pixel noise and missed detections, for :func:`image_robustness_figure`.

    Parameters
    ----------
    curves : mapping of str to mapping
        Per camera (at most two), ``{"rows": [...]}`` with one row per noise level: ``sigma_px``,
        ``misclassification_rate`` and ``fraction_within_2_sigma_of_a_boundary`` (rows with ``sigma_px == 0`` are skipped).
    exact_rows : sequence of mapping
        The exact simulator per noise level: ``sigma_px``, ``captured``, ``games`` (may be empty).
    fixed_rows : sequence of mapping
        The fixed-step closed loop per pursuer and noise level: ``pursuer`` (a label), ``sigma_px``, ``captured``, ``games``.
    count : sequence of mapping, optional
        The frame count of the seven-point comparison: ``p``, ``one_point_frame``, ``seven_point_frame``.
    miss_rows : sequence of mapping, optional
        Missed detections: ``detection_p``, ``mean_burst`` (``None``: independent), ``captured``, ``games``.
    """

    curves: Mapping[str, Mapping[str, Any]]
    exact_rows: Sequence[Mapping[str, Any]]
    fixed_rows: Sequence[Mapping[str, Any]]
    count: Sequence[Mapping[str, Any]] = ()
    miss_rows: Sequence[Mapping[str, Any]] = ()


@dataclass(frozen=True)
class HjiFields:
    """One HJI study at one evader speed, for :func:`hji_gap_figure` and :func:`hji_controls_figure`.

    Parameters
    ----------
    speed : float
        The evader's speed the fields were solved for (the partition drawn is ``P(speed)``).
    fields : sequence of verify.paper.game.hji.CaptureTimeField
        The first-reach times on the study's grid sequence, coarsest first (three grids for Richardson extrapolation);
        the controls are read from the last, finest one.
    """

    speed: float
    fields: Sequence[CaptureTimeField]


@dataclass(frozen=True)
class AxisBounds:
    """The value bounds on the y-axis, for :func:`value_bounds_axis_figure`.

    Parameters
    ----------
    rows : sequence of mapping
        The evidence records of ``value-bounds`` with ``x == 0``, one per state and speed: ``speed``, ``y``,
        ``synthesis``, ``lower``, ``upper``, ``hji``, ``hji_error`` (``None`` where undecided, drawn as a gap).
    """

    rows: Sequence[Mapping[str, Any]]


@dataclass(frozen=True)
class AtlasMap:
    """One claim's statuses and key figure over the atlas grid, for :func:`atlas_map_figure`.

    Parameters
    ----------
    claim, title : str
        The claim's id and title.
    rho_v, rho_d : tuple of float
        The grid's axes, of lengths ``n_v`` and ``n_d``.
    status : ndarray of str, shape (n_v, n_d)
        Each cell's status word (``""`` where the claim did not run).
    value : ndarray of float, shape (n_v, n_d)
        Each cell's key figure, ``nan`` where there is none.
    value_name, value_unit : str or None
        The key figure's name and unit (``None``: the claim has none).
    paper_point : tuple of float
        The paper's ``(rho_v, rho_d)``, marked on the map.
    ve_fraction : float
        ``Ve / Ve_max`` of every cell.
    colours : mapping
        Each status word, in the legend's order, to its fill colour (hex without ``#``; the statuses' own colours).
    """

    claim: str
    title: str
    rho_v: tuple
    rho_d: tuple
    status: Any
    value: Any
    value_name: str | None
    value_unit: str
    paper_point: tuple
    ve_fraction: float
    colours: Mapping[str, str]


def _edges(axis) -> np.ndarray:
    a = np.asarray(axis, float)
    if a.size == 1:
        return np.array([a[0] - 0.05, a[0] + 0.05])
    mid = (a[1:] + a[:-1]) / 2
    return np.concatenate([[a[0] - (mid[0] - a[0])], mid, [a[-1] + (a[-1] - mid[-1])]])


def atlas_map_figure(data: AtlasMap) -> Figure:
    """The claim atlas map of one claim: each cell coloured by its status over ``(rho_v, rho_d)``, the key figure as
    contours (labelled), the curve where the barrier closes (Lemma 7: ``rho_v = tan(S)/rho_d``) and the paper's point."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from verify.paper.params import barrier_closes
    order = list(data.colours)
    code = np.full(data.status.shape, np.nan)
    for k, st in enumerate(order):
        code[data.status == st] = k
    fig, ax = plt.subplots(figsize=(4.0, 3.3))
    cmap = ListedColormap([f"#{data.colours[st]}" for st in order])
    ax.pcolormesh(_edges(data.rho_d), _edges(data.rho_v), np.ma.masked_invalid(code), cmap=cmap, vmin=-0.5,
                  vmax=len(order) - 0.5, edgecolors="white", linewidth=0.4, rasterized=True)
    # the barrier closes above this curve (Lemma 7), from the parameters' own test
    dd, vv = np.meshgrid(np.linspace(min(data.rho_d[0], 0.05), 1.0, 240), np.linspace(0.01, 0.99, 240))
    closes = np.vectorize(barrier_closes)(vv, dd).astype(float)
    ax.contour(dd, vv, closes, levels=[0.5], colors="black", linewidths=1.0, linestyles="--")
    finite = np.isfinite(data.value)
    if data.value_name and finite.sum() >= 4 and min(data.status.shape) >= 2 and np.ptp(data.value[finite]) > 0:
        cs = ax.contour(np.asarray(data.rho_d), np.asarray(data.rho_v), np.ma.masked_invalid(data.value), levels=6,
                        colors="#1f3a93", linewidths=0.8)
        ax.clabel(cs, fontsize=8, fmt="%.3g")
    ax.plot([data.paper_point[1]], [data.paper_point[0]], marker="*", color="gold", markeredgecolor="black",
            markersize=11, linestyle="none", label="the paper's parameters")
    ax.set_xlabel(r"$\rho_d = b/l$")
    ax.set_ylabel(r"$\rho_v = V_e^{max}/V_p^{max}$")
    ex, ey = _edges(data.rho_d), _edges(data.rho_v)
    ax.set_xlim(max(ex[0], 0.0), min(ex[-1], 1.0 + (ex[-1] - data.rho_d[-1])))
    ax.set_ylim(max(ey[0], 0.0), min(ey[-1], 1.0))
    present = [st for st in order if (data.status == st).any()]
    handles = [Patch(facecolor=f"#{data.colours[st]}", label=st) for st in present]
    handles.append(plt.Line2D([], [], color="black", linestyle="--", label="barrier closes (Lemma 7)"))
    if data.value_name and finite.sum() >= 4:
        unit = f" [{data.value_unit}]" if data.value_unit else ""
        handles.append(plt.Line2D([], [], color="#1f3a93", label=f"{data.value_name}{unit}"))
    handles.append(plt.Line2D([], [], marker="*", color="gold", markeredgecolor="black", linestyle="none",
                              label="the paper's parameters"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    ax.set_title(f"{data.claim}: {data.title}" + f"  ($V_e = {data.ve_fraction:g}\\,V_e^{{max}}$)", fontsize=9)
    return fig


def _numeric(p: GameParameters) -> dict:
    return {l: p.l, b: p.b, Vp: p.Vp_max, Ve: p.Ve_max, rho_v: p.rho_v}


def _length(sym: str, p: GameParameters, note: str = "") -> str:
    """An axis label for a length coordinate: ``$x/l$`` when ``l = 1`` (the plotted numbers are then in units of
    ``l``), else the symbol with the value of ``l`` stated."""
    unit = f"${sym}/l$" if p.l == 1 else f"${sym}$ (length units, $l = {p.l:g}$)"
    return f"{unit} {note}".strip()


def _time(p: GameParameters, what: str = "capture time $T$") -> str:
    """An axis label for a time: in units of ``l / Vp_max`` when both are 1."""
    return f"{what} ($l/V_p^{{\\max}}$)" if p.l == 1 and p.Vp_max == 1 else f"{what} (time units)"


def _square(height: float = 3.9):
    """One equal-aspect panel at the text width; the room right of it holds a legend (``fig.legend`` 'outside')."""
    return plt.subplots(figsize=(WIDTH, height), layout="constrained")


def _legend_right(fig, ax, **kw) -> None:
    """The legend of ``ax`` outside the axes, on the right of the figure (constrained layout keeps it on the page)."""
    fig.legend(*ax.get_legend_handles_labels(), loc="outside right upper", **kw)


def _legend_below(fig, ax, ncols: int = 3, **kw) -> None:
    """The legend of ``ax`` (shared by every panel) below the panels."""
    fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncols=ncols, **kw)


def singular_surfaces_figure(p: GameParameters) -> Figure:
    """Quadrant I: UP, the straight paths, the TS (Eq. (9)), the barrier, the US, and the zero set of (A.2)."""
    num = _numeric(p)
    T, B, P = transition_surface(), barrier(), retro_path()
    fx = sp.lambdify(s, T.x.subs(num), "numpy")
    fy = sp.lambdify(s, T.y.subs(num), "numpy")
    fig, ax = _square()
    th = np.linspace(0, math.pi / 2, 200)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), color="0.6", lw=1, label="terminal circle")
    up = np.linspace(0, p.S, 100)
    ax.plot(p.l * np.sin(up), p.l * np.cos(up), "k", lw=3, label="UP ($|s|<S$)")
    # a few straight retro-time paths, each until it meets the y-axis or switches (Lemmas 8-9)
    px = sp.lambdify((s, tau), P.forward[0].subs(num), "numpy")
    py = sp.lambdify((s, tau), P.forward[1].subs(num), "numpy")
    tau_c = p.l / p.Ve_max
    for k, sv in enumerate(np.linspace(0.05, p.S, 9)):
        tau_s = p.b * math.cos(sv) / (p.Vp_max * math.sin(sv))
        tt = np.linspace(0, min(tau_c, tau_s), 50)
        ax.plot(px(sv, tt), py(sv, tt), color="tab:gray", lw=0.8, ls=":",
                label="straight retro-time paths" if k == 0 else None)
    if p.s_c < p.S:
        ss = np.linspace(p.s_c, p.S, 300)
        ax.plot(fx(ss), fy(ss), color="tab:red", lw=2, label="TS, Eq. (9)")
    bs = [float(e.subs(num)) for e in B.start]
    be = [float(e.subs(num)) for e in B.end]
    ax.plot([bs[0], be[0]], [bs[1], be[1]], color="magenta", lw=2, label="BS (Lemma 7)")
    top = max(3.0 * p.y_c, 4.0)
    ax.plot([0, 0], [p.y_c, top], color="tab:blue", lw=3, label="US ($y \\geq y_c$)")
    # zero set of the quartic (A.2): the whole curve of Eq. (9), of which the TS is one arc
    F = sp.lambdify((x, y), eliminate_s().generator.subs(num), "numpy")
    X, Y = np.meshgrid(np.linspace(0, top, 400), np.linspace(0, top, 400))
    ax.contour(X, Y, F(X, Y), levels=[0], colors="tab:orange", linewidths=0.8, linestyles="--")
    ax.plot([], [], color="tab:orange", ls="--", lw=0.8, label="$F=0$, Eq. (A.2)")
    ax.set_xlim(0, top)
    ax.set_ylim(0, top)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p))
    ax.set_title(f"Singular surfaces, quadrant I ($\\rho_v={p.rho_v:g}$, $\\rho_d={p.rho_d:g}$)")
    _legend_right(fig, ax)
    return fig


def radial_map_figure() -> Figure:
    """``g(r)`` of Lemma 3 for several ``(xi, psi)``, both signs of ``xi + psi``; ``z0 = -1``."""
    g = radial_map().g
    fig, ax = plt.subplots(figsize=(WIDTH, 3.4), layout="constrained")
    rr = np.linspace(0, 6, 300)
    for xv, pv in [(1.0, 1.0), (1.0, 0.2), (0.6, 0.5), (0.24, -0.73)]:
        f = sp.lambdify(r, g.subs({xi_unit: xv, psi: pv, z0: -1}), "numpy")
        ax.plot(rr, f(rr) * np.ones_like(rr), label=f"$\\xi={xv:g},\\ \\psi={pv:g}$")
    ax.axhline(0, color="0.5", lw=0.5)
    ax.set_xlabel("$r$, distance of the evader from the robot (units of $|z_0|$)")
    ax.set_ylabel(r"$g(r) = \bar r$, image radius")
    ax.set_title("Lemma 3: $g$ increases iff $\\xi+\\psi>0$ ($z_0=-1$)")
    _legend_right(fig, ax)
    return fig


def phase_diagram_figure(p: GameParameters, data: PhaseDiagram) -> Figure:
    """Theorem 4 / Lemma 7: where the barrier closes over ``(rho_v, rho_d)``, with the paper's example marked."""
    fig, ax = _square(height=4.0)
    ax.contourf(data.rho_v, data.rho_d, np.asarray(data.closes).astype(float), levels=[-0.5, 0.5, 1.5], colors=["#d8efd8", "#f3d0d0"])
    ax.fill([], [], color="#d8efd8", label="barrier open: capture everywhere")
    ax.fill([], [], color="#f3d0d0", label="barrier closes")
    rv = np.linspace(0.02, 0.98, 400)
    ax.plot(rv, np.sqrt(1 - rv**2) / rv**2, "k", lw=1.5, label=r"$\rho_v = \tan S/\rho_d$")
    ax.plot([p.rho_v], [p.rho_d], "b*", ms=10, label="paper's example")
    ax.plot([p.Ve / p.Vp_max], [p.rho_d], "c*", ms=8, label=r"$V_e$ partition")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_xlabel(r"$\rho_v = V_e^{\max}/V_p^{\max}$")
    ax.set_ylabel(r"$\rho_d = b/l$")
    ax.text(0.25, 0.5, "capture everywhere\n(TS exists)", ha="center", fontsize=8)
    ax.text(0.85, 0.85, "barrier\ncloses", ha="center", fontsize=8)
    ax.set_aspect("equal")
    _legend_right(fig, ax)
    ax.set_title("Theorem 4 / Lemma 7: where the barrier closes")
    return fig


def _draw_partition(ax, p: GameParameters, speed: float, color: str, label: str, extent: float, fill: bool = False):
    from verify.paper.game import Partition
    P = Partition.from_params(p, speed)
    S = P.surfaces
    ss = np.linspace(S.s_c, S.usable_part_angle, 300)
    tx, ty = S.transition_surface(ss)
    up = np.linspace(0, S.usable_part_angle, 100)
    ax.plot(S.l * np.sin(up), S.l * np.cos(up), color=color, lw=3)
    ax.plot(tx, ty, color=color, lw=1.8, label=f"{label}: TS")
    ax.plot([S.bup[0], S.barrier_end[0]], [S.bup[1], S.barrier_end[1]], color=color, lw=1.8, ls="--")
    ax.plot([0, 0], [S.y_c, extent], color=color, lw=3, alpha=0.6)
    return P


def partition_figure(p: GameParameters, extent: float = 4.0) -> Figure:
    """Fig. 2(b): ``R_S`` (straight) and ``R_R`` (rotate) of ``P(Ve_max)`` over all four quadrants, from the classifier."""
    from verify.paper.game import Partition, Region
    P = Partition.from_params(p)
    g = np.linspace(-extent, extent, 801)
    X, Y = np.meshgrid(g, g)
    c = P.classify(X, Y)
    fig, ax = _square()
    img = np.where(c.region == Region.CAPTURED, 0, np.where(c.straight, 1, 2))
    ax.contourf(X, Y, img, levels=[-0.5, 0.5, 1.5, 2.5], colors=["white", "#9ecae1", "#fdd0a2"])
    ax.plot([-extent, -p.l], [0, 0], color="tab:orange", lw=2.5)
    ax.plot([p.l, extent], [0, 0], color="tab:orange", lw=2.5, label="DS")
    ax.plot([0, 0], [P.surfaces.y_c, extent], color="tab:blue", lw=3, label="US")
    ax.plot([0, 0], [-P.surfaces.y_c, -extent], color="tab:blue", lw=3)
    th = np.linspace(0, 2 * np.pi, 400)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), color="0.3", lw=1, label="capture circle")
    ax.fill([], [], color="#9ecae1", label="$R_S$: straight")
    ax.fill([], [], color="#fdd0a2", label="$R_R$: rotate")
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p, "(heading)"))
    ax.set_title(f"Fig. 2(b): the partition $P(V_e^{{\\max}})$, $V_e^{{\\max}}={p.Ve_max:g}$")
    _legend_right(fig, ax)
    return fig


def two_partitions_figure(p: GameParameters, extent: float = 3.0) -> Figure:
    """Figs. 3 and 4: ``P(Ve_max)`` and ``P(Ve)`` in quadrant I, the ``s`` intervals, and ``R_S' - R_S`` shaded."""
    from verify.paper.game import Partition
    A, B = Partition.from_params(p), Partition.from_params(p, p.Ve)
    g = np.linspace(0, extent, 700)
    X, Y = np.meshgrid(g, g)
    a, c = A.classify(X, Y), B.classify(X, Y)
    band = c.straight & ~a.straight
    fig, ax = _square()
    ax.contourf(X, Y, band.astype(float), levels=[0.5, 1.5], colors=["#c7e9c0"])
    _draw_partition(ax, p, p.Ve_max, "tab:red", f"$P(V_e^{{\\max}}={p.Ve_max:g})$", extent)
    _draw_partition(ax, p, p.Ve, "tab:purple", f"$P(V_e={p.Ve:g})$", extent)
    th = np.linspace(0, np.pi / 2, 200)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), color="0.5", lw=0.8)
    for ang, lab in [(A.surfaces.s_c, "$s_c$"), (A.surfaces.usable_part_angle, "$S$"), (B.surfaces.s_c, "$s_c'$"),
                     (B.surfaces.usable_part_angle, "$S'$")]:
        ax.plot([0, 1.12 * p.l * np.sin(ang)], [0, 1.12 * p.l * np.cos(ang)], color="0.4", lw=0.6, ls=":")
        ax.text(1.17 * p.l * np.sin(ang), 1.17 * p.l * np.cos(ang), lab, fontsize=8)
    ax.fill([], [], color="#c7e9c0", label="$R_S' - R_S$ (Fig. 4)")
    ax.plot(*p.q1, "ko", ms=4)
    ax.text(p.q1[0] + 0.05, p.q1[1], "$q_1$", fontsize=8)
    ax.set_xlim(0, extent)
    ax.set_ylim(0, extent)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p))
    ax.set_title("Figs. 3-4: two partitions and $R_S' - R_S$")
    ax.plot([], [], color="0.4", lw=3, label="UP (thick), US (thick, faded)")
    ax.plot([], [], color="0.4", lw=1.8, ls="--", label="BS (dashed)")
    _legend_right(fig, ax)
    return fig


def fig10_roots_figure(p: GameParameters) -> Figure:
    """Fig. 10 and Observation 6.2: the TS, the zero set of (A.2), and the roots of ``F_phi`` on two rays."""
    from verify.paper.game import SingularSurfaces
    from verify.paper.game.surfaces import quartic_positive_roots
    S = SingularSurfaces.from_params(p)
    fig, ax = _square(height=4.8)
    ss = np.linspace(S.s_c, S.usable_part_angle, 300)
    tx, ty = S.transition_surface(ss)
    ax.plot(tx, ty, color="tab:red", lw=2, label="TS")
    F = sp.lambdify((x, y), eliminate_s().generator.subs(_numeric(p)), "numpy")
    g = np.linspace(0, 6, 600)
    X, Y = np.meshgrid(g, g)
    ax.contour(X, Y, F(X, Y), levels=[0], colors="tab:orange", linewidths=0.8, linestyles="--")
    ax.plot([], [], color="tab:orange", ls="--", lw=0.8, label="$F=0$")
    for ph, col in [(0.3, "tab:green"), (0.04, "tab:purple")]:
        R = quartic_positive_roots(S, ph)
        ax.plot([0, 6 * np.sin(ph)], [0, 6 * np.cos(ph)], color=col, lw=0.7, label=f"ray $\\phi={ph:g}$")
        ax.plot(R * np.sin(ph), R * np.cos(ph), "o", color=col, ms=4, label=f"$R_\\phi$ (roots of $F_\\phi$), $\\phi={ph:g}$")
    th = np.linspace(0, np.pi / 2, 200)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), color="0.5", lw=0.8, label="capture circle")
    ax.set_xlim(0, 3)
    ax.set_ylim(0, 6)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p))
    ax.set_title(r"Fig. 10: $r_\phi = \min R_\phi$ on the TS")
    _legend_right(fig, ax)
    return fig


def regions_figure(p: GameParameters, extent: float = 3.5) -> Figure:
    """Fig. 2(a): Regions I, II, III (and the fan at ``(0, y_c)``) of quadrant I from the synthesis, with the surfaces."""
    from verify.paper.game import Synthesis
    Sy = Synthesis.from_params(p)
    S = Sy.partition.surfaces
    g = np.linspace(1e-4, extent, 500)
    X, Y = np.meshgrid(g, g)
    F = Sy.value(X, Y)
    fam = np.where(F.family == 6, 5, F.family).astype(float)
    fig, ax = _square()
    colors = ["white", "#9ecae1", "#6baed6", "#fdae6b", "#e7969c", "#c7e9c0"]  # captured, I, US, II, fan, III
    ax.contourf(X, Y, fam, levels=np.arange(-0.5, 6.0, 1.0), colors=colors)
    for _code, lab, col in [(1, "Region I", colors[1]), (3, "Region II", colors[3]), (4, "fan at $(0, y_c)$", colors[4]),
                           (5, "Region III", colors[5])]:
        ax.fill([], [], color=col, label=lab)
    ss = np.linspace(S.s_c, S.usable_part_angle, 300)
    tx, ty = S.transition_surface(ss)
    ax.plot(tx, ty, color="tab:red", lw=2, label="TS")
    ax.plot([S.bup[0], S.barrier_end[0]], [S.bup[1], S.barrier_end[1]], color="magenta", lw=2, label="BS")
    ax.plot([0, 0], [S.y_c, extent], color="tab:blue", lw=3, label="US")
    ax.plot([p.l, extent], [0, 0], color="tab:orange", lw=3, label="DS")
    up = np.linspace(0, S.usable_part_angle, 100)
    ax.plot(p.l * np.sin(up), p.l * np.cos(up), "k", lw=3, label="UP")
    trib = Sy.tributaries()
    ax.plot(*trib["II_edge"], color="darkgreen", ls="--", lw=1.2, label="tributary (fan edges)")
    ax.plot(*trib["III_edge"], color="darkgreen", ls="--", lw=1.2)
    ax.set_xlim(0, extent)
    ax.set_ylim(0, extent)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p))
    ax.set_title("Fig. 2(a): regions of quadrant I (synthesis)")
    _legend_right(fig, ax)
    return fig


def value_function_figure(p: GameParameters, extent: float = 4.0) -> Figure:
    """Contours of the capture time ``V`` with the evader's optimal directions (Eq. (8)), whole plane.

    ``extent`` is in units of ``l`` (the drawing scales with the game)."""
    from verify.paper.game import Synthesis
    Sy = Synthesis.from_params(p)
    extent = extent * p.l
    g = np.linspace(-extent, extent, 241)
    X, Y = np.meshgrid(g, g)
    F = Sy.value(X, Y)
    fig, ax = _square()
    vmax = float(np.nanmax(F.V)) if np.isfinite(F.V).any() else 0.0
    levels = np.linspace(0.0, vmax, 9)[1:]   # eight levels whatever the time scale (l / Vp_max)
    if vmax > 0:
        cs = ax.contour(X, Y, F.V, levels=levels, cmap="viridis", linewidths=0.8)
        ax.clabel(cs, fontsize=8, fmt="%.3g")
        cb = fig.colorbar(cs, ax=ax, shrink=0.7, location="bottom")
        cb.set_label(_time(p, "capture time $V$"))
    q = np.linspace(-extent, extent, 17)
    QX, QY = np.meshgrid(q, q)
    Fq = Sy.value(QX, QY)
    dx, dy = Fq.evader_direction
    ax.quiver(QX, QY, dx, dy, color="tab:red", scale=30, width=0.003, label="evader's optimal direction, Eq. (8)")
    th = np.linspace(0, 2 * np.pi, 300)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), "k", lw=1, label="capture circle")
    ax.plot([], [], color=plt.get_cmap("viridis")(0.5), lw=0.8, label="level sets of $V$ (labelled)")
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p, "(heading)"))
    ax.set_title("Capture time $V$ and the evader's optimal direction")
    _legend_right(fig, ax)
    return fig


def ocp_trajectories_figure(p: GameParameters, data: OcpTrajectories, extent: float = 4.0) -> Figure:
    """CasADi minimum-time trajectories (``data.paths``), drawn in the reduced space over the partition ``P(Ve_max)``."""
    from verify.paper.game import Partition
    P = Partition.from_params(p)
    g = np.linspace(-extent, extent, 601)
    X, Y = np.meshgrid(g, g)
    c = P.classify(X, Y)
    img = np.where(c.region == 0, 0, np.where(c.straight, 1, 2))
    fig, ax = _square()
    ax.contourf(X, Y, img, levels=[-0.5, 0.5, 1.5, 2.5], colors=["white", "#c6dbef", "#fdd0a2"])
    for k, (xs, ys, _lab) in enumerate(data.paths):
        ax.plot(xs, ys, lw=1.3, label=f"OCP solutions ({len(data.paths)}), one colour each" if k == 0 else None)
        ax.plot(xs[0], ys[0], "ko", ms=3, label="start" if k == 0 else None)
    th = np.linspace(0, 2 * np.pi, 300)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), "k", lw=1, label="capture circle")
    ax.fill([], [], color="#c6dbef", label="$R_S$: straight")
    ax.fill([], [], color="#fdd0a2", label="$R_R$: rotate")
    ax.set_aspect("equal")
    ax.set_xlim(-extent, extent)
    ax.set_ylim(-extent, extent)
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p, "(heading)"))
    ax.set_title("CasADi minimum-time play over $P(V_e^{\\max})$")
    _legend_right(fig, ax)
    return fig


def theorem1_figure(p: GameParameters, plays: Theorem1Plays, extent: float = 1.6) -> Figure:
    """Fig. 5: the plays of ``Pi_P(Ve)`` and ``Pi_P(Ve_max)`` from ``q1`` against ``Gamma_P(Ve)``, reduced and realistic space."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(WIDTH, 4.6), layout="constrained")
    _draw_partition(a1, p, p.Ve_max, "tab:blue", "$P(V_e^{\\max})$", extent)
    _draw_partition(a1, p, p.Ve, "tab:cyan", "$P(V_e)$", extent)
    th = np.linspace(0, 2 * np.pi, 300)
    a1.plot(p.l * np.sin(th), p.l * np.cos(th), "k", lw=1)
    for tr, col, lab in ((plays.pi_ve, "c", "$\\Pi_{P(V_e)}$"), (plays.pi_vmax, "b", "$\\Pi_{P(V_e^{\\max})}$")):
        d = tr.arrays()
        a1.plot(d["x"], d["y"], color=col, lw=2, label=f"{lab}: $T$ = {d['t'][-1]:.4f}")
        a2.plot(d["Px"], d["Py"], color=col, lw=2, label=f"pursuer, {lab}")
        a2.plot(d["Ex"], d["Ey"], color=col, lw=1, ls="--", label=f"evader vs {lab}")
        a2.plot(d["Px"][-1] + p.l * np.cos(th), d["Py"][-1] + p.l * np.sin(th), color=col, lw=0.6)
    a1.plot(*p.q1, "ko", ms=4)
    a1.annotate("$q_1$", p.q1, textcoords="offset points", xytext=(4, 4))
    a1.set_xlim(0, extent)
    a1.set_ylim(0, extent)
    a1.set_aspect("equal")
    a1.set_xlabel(_length("x", p))
    a1.set_ylabel(_length("y", p))
    a1.plot([], [], color="tab:blue", lw=3, label="$P(V_e^{\\max})$: UP, US (thick), BS (dashed)")
    a1.plot([], [], color="tab:cyan", lw=3, label="$P(V_e)$: UP, US (thick), BS (dashed)")
    a1.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16))
    a1.set_title("reduced space")
    a2.set_aspect("equal")
    a2.set_xlabel(_length("X", p))
    a2.set_ylabel(_length("Y", p))
    a2.plot([], [], color="0.4", lw=0.6, label="capture circle at the end")
    a2.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16))
    a2.set_title("realistic space")
    return fig


def omega_map_figure(p: GameParameters, data: OmegaMaps) -> Figure:
    """Corollary 1: the time ``Pi_P(Ve)`` saves over ``Pi_P(Ve_max)`` on ``R_S' - R_S`` (quadrant I), one panel per speed."""
    maps, extent = data.maps, data.extent
    fig, axes = plt.subplots(1, len(maps), figsize=(WIDTH, 1.3 + WIDTH / max(len(maps), 2)), squeeze=False,
                             layout="constrained", sharey=True)
    th = np.linspace(0, np.pi / 2, 100)
    top = max([float(np.nanmax(img)) for _, img in maps if np.isfinite(img).any()] + [1e-12])
    for k, (ax, (v, img)) in enumerate(zip(axes[0], maps)):
        im = ax.imshow(img, origin="lower", extent=(0, extent, 0, extent), cmap="viridis", vmin=0.0, vmax=top)
        ax.plot(p.l * np.sin(th), p.l * np.cos(th), "k", lw=1)
        ax.set_title(f"$V_e = {v:g}$")
        ax.set_xlabel(_length("x", p))
        if k == 0:
            ax.set_ylabel(_length("y", p))
    cb = fig.colorbar(im, ax=axes[0].tolist(), location="bottom", shrink=0.6)
    cb.set_label(_time(p, "time saved $T_{\\Pi_P(V_e^{\\max})} - T_{\\Pi_P(V_e)}$ on $R_S' - R_S$ (blank: outside)"))
    return fig


def lemma2_cycle_figure(p: GameParameters, data: CycleDrawing, extent: float = 1.6) -> Figure:
    """Fig. 6 / Lemma 2: the cycle's arcs C2 (rotate, ``Ve_max``) and C1 (straight, ``Ve``) over ``P(Ve_max)`` and ``P(Ve)``.

    Panels: quadrant I with both partitions; the cycle in coordinates
    along and across the chord ``q -> q2`` (the arcs nearly overlap at true scale); the realistic space.
    """
    from verify.paper.game import Partition
    A, B = Partition.from_params(p), Partition.from_params(p, p.Ve)
    fig, m = plt.subplot_mosaic([["A", "L"], ["B", "C"]], figsize=(WIDTH, 6.0), layout="constrained")
    axes = [m["A"], m["B"], m["C"]]
    g = np.linspace(0, extent, 500)
    X, Y = np.meshgrid(g, g)
    band = B.classify(X, Y).straight & ~A.classify(X, Y).straight
    q, q2 = np.asarray(data.q, float), np.asarray(data.q2, float)
    arcs, realistic = {"C2": data.c2, "C1": data.c1}, data.realistic
    ax = axes[0]
    ax.contourf(X, Y, band.astype(float), levels=[0.5, 1.5], colors=["#c7e9c0"])
    _draw_partition(ax, p, p.Ve_max, "tab:red", f"$P(V_e^{{\\max}}={p.Ve_max:g})$", extent)
    _draw_partition(ax, p, p.Ve, "tab:purple", f"$P(V_e={p.Ve:g})$", extent)
    th = np.linspace(0, np.pi / 2, 300)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), color="0.5", lw=0.8)
    ax.plot(*data.capture, color="tab:gray", lw=1.0, ls="-.", label="$\\Pi_{P(V_e^{\\max})}$ from $q$: captured")
    for xs, ys, lab in data.others:
        ax.plot(xs, ys, color="k", lw=0.9, ls=":", label=lab)
    ax.plot(*arcs["C2"], color="tab:orange", lw=2.2, label="C2: rotate, $V_e^{\\max}$")
    ax.plot(*arcs["C1"], color="tab:blue", lw=1.2, label="C1: straight, $V_e$")
    ax.plot(*q, "ko", ms=3)
    ax.text(q[0], q[1], "  $q$", fontsize=8, va="top")
    ax.fill([], [], color="#c7e9c0", label="$R_S' - R_S$")
    ax.set_xlim(0, extent)
    ax.set_ylim(0, extent)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p))
    ax.set_title("the cycle over both partitions (quadrant I)")
    ax.plot([], [], color="0.4", lw=1.8, ls="--", label="BS of each partition (dashed)")
    m["L"].axis("off")
    m["L"].legend(*ax.get_legend_handles_labels(), loc="center")
    # chord coordinates: along (0 at q, 1 at q2) and across (signed, in units of l)
    d = q2 - q
    L2 = float(d @ d)
    nrm = np.array([-d[1], d[0]]) / math.sqrt(L2)
    ax = axes[1]
    for key, col, lab in (("C2", "tab:orange", "C2: rotate in place, evader at $V_e^{\\max}$"),
                          ("C1", "tab:blue", "C1: straight, evader at $V_e$")):
        xs, ys = (np.asarray(v) - c for v, c in zip(arcs[key], q))
        ax.plot((xs * d[0] + ys * d[1]) / L2, (xs * nrm[0] + ys * nrm[1]) / p.l, color=col, lw=2, label=lab)
    ax.plot([0], [0], "ko", ms=4)
    ax.plot([1], [0], "ks", ms=4)
    ax.text(0, 0, "  $q$", fontsize=8, va="top")
    ax.text(1, 0, "  $q_2$", fontsize=8, va="bottom")
    ax.set_xlabel("along the chord $q \\to q_2$ (fraction of $|q_2 - q|$)")
    ax.set_ylabel("across the chord ($/l$)")
    ax.set_title(f"chord coordinates ($|q_2 - q| = {math.sqrt(L2):.3g}\\,l$)")
    ax.legend(loc="best")
    ax = axes[2]
    ax.plot(realistic["Px"], realistic["Py"], color="tab:red", lw=1.0, label="pursuer")
    ax.plot(realistic["Ex"], realistic["Ey"], color="tab:green", lw=1.0, label="evader")
    ax.plot(realistic["Px"][0], realistic["Py"][0], "o", color="tab:red", ms=4)
    ax.plot(realistic["Ex"][0], realistic["Ey"][0], "o", color="tab:green", ms=4)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("X", p))
    ax.set_ylabel(_length("Y", p))
    ax.set_title(data.realistic_title)
    ax.legend(loc="best")
    return fig


def fig8_mirror_projection_figure(p: GameParameters, cameras=None, samples: int = 12, seed: int = 8) -> Figure:
    """Fig. 8: the critical curves (UP, TS, BS, US, DS) of the reduced space projected by a parabolic and a hyperbolic mirror.

    ``cameras`` is a list of ``(title, UnifiedCamera, Mirror)``; by default the printed parabolic
    entry ``(d_fv, d, a) = (0.1, 0.3, 0.5)`` and the hyperbolic entry ``(0.1, 0.3, 0.5)``. A few
    random evader detections are drawn where the unified model puts them (dots, coloured by the
    control region) and where the ray-traced mirror puts them, divided by the fitted scale (crosses).
    """
    from verify.paper.game.partition import Partition
    from verify.paper.game.surfaces import SingularSurfaces
    from verify.paper.image.mirrors import HyperbolicMirror, ParabolicMirror, fit_scale
    from verify.paper.image.projection import UnifiedCamera
    if cameras is None:
        cameras = [("parabolic, $d_{fv}=0.1$, $a=0.5$", UnifiedCamera.parabolic(0.1, 0.3, 0.5), ParabolicMirror(0.1)),
                   ("hyperbolic, $d=0.3$, $d_{fv}=0.1$, $a=0.5$", UnifiedCamera.hyperbolic(0.1, 0.3, 0.5),
                    HyperbolicMirror.from_table(0.3, 0.1))]
    surf = SingularSurfaces.from_params(p)
    curves = surf.curves(n=300)
    colors = {"UP": "k", "TS": "tab:red", "BS": "magenta", "US": "tab:blue", "DS": "tab:green"}
    rng = np.random.default_rng(seed)
    ext = 4 * surf.y_c
    rad = np.concatenate([rng.uniform(1.02 * p.l, 1.5 * p.l, samples // 2), rng.uniform(1.5 * p.l, ext, samples - samples // 2)])
    ang = rng.uniform(-math.pi, math.pi, samples)
    # a few detections near the front and back of the robot (Region I, the US), the rest at random
    sx = np.concatenate([[0.15, -0.2, 0.1, 0.0], rad * np.sin(ang)])
    sy = np.concatenate([[1.1, 1.15, -1.2, 2.5 * p.y_c], rad * np.cos(ang)])
    samples = sx.size
    straight = Partition.from_params(p).classify(sx, sy).straight
    fig, axes = plt.subplots(1, len(cameras), figsize=(WIDTH, 1.6 + WIDTH / max(len(cameras), 2)), squeeze=False,
                             layout="constrained")
    axes = axes[0]
    for ax, (title, cam, mirror) in zip(axes, cameras):
        for key, segs in curves.items():
            for k, (cx, cy) in enumerate(segs):
                xb, yb = cam.project_state(cx, cy)
                ax.plot(xb, yb, color=colors[key], lw=2.5 if key == "UP" else 1.3, label=key if k == 0 else None)
        th = np.linspace(0, 2 * math.pi, 400)
        gl = float(abs(cam.g(p.l)))
        ax.plot(gl * np.sin(th), gl * np.cos(th), color="0.6", lw=0.8, label="image of the capture circle")
        if cam.xi > 0:
            rb = cam.image_radius_bound
            ax.plot(rb * np.sin(th), rb * np.cos(th), color="0.8", lw=0.8, ls="--", label="image of the horizon")
        xb, yb = cam.project_state(sx, sy)
        P = np.column_stack([sx, sy, np.full(samples, cam.z0)])
        tr = mirror.trace(P)
        s, rel, _ = fit_scale(np.column_stack([xb, yb]), tr.image)
        ax.scatter(xb[straight], yb[straight], s=22, color="tab:orange", zorder=3, label="evader, $R_S$ (straight)")
        ax.scatter(xb[~straight], yb[~straight], s=22, color="tab:purple", zorder=3, label="evader, $R_R$ (rotate)")
        ax.scatter(tr.image[:, 0] / s, tr.image[:, 1] / s, marker="x", s=40, color="k", lw=0.8, zorder=4,
                   label="ray-traced image / fitted scale")
        ax.set_aspect("equal")
        ax.set_xlabel(r"$\bar x$ (image plane)")
        ax.set_ylabel(r"$\bar y$ (image plane)")
        ax.set_title(f"{title}\n$\\xi={cam.xi:.3f}$, $\\psi={cam.psi:.3f}$; scale {s:.3g}, residual {rel:.0e}")
    _legend_below(fig, axes[0], ncols=3)
    return fig


def image_partition_figure(p: GameParameters, cameras: Mapping[str, UnifiedCamera], detections: int = 1500,
                           seed: int = 3) -> Figure:
    """Theorem 3: the partition's boundaries in the image of each camera, with sample evader detections coloured by the image law.

    ``cameras`` maps a panel title to its :class:`~verify.paper.image.projection.UnifiedCamera`, one panel each.
    """
    from verify.paper.game.surfaces import SingularSurfaces
    from verify.paper.image.strategy import ImageStrategy
    S = SingularSurfaces.from_params(p)
    fig, axes = plt.subplots(1, len(cameras), figsize=(WIDTH, 1.5 + WIDTH / max(len(cameras), 2)), squeeze=False,
                             layout="constrained")
    axes = axes[0]
    rng = np.random.default_rng(seed)
    ext = 4 * S.y_c
    rr = p.l + (1.6 * S.y_c - p.l) * np.sqrt(rng.random(detections))   # detections near the straight region
    aa = rng.uniform(-math.pi, math.pi, detections)
    X, Y = rr * np.sin(aa), rr * np.cos(aa)
    colors = {1: "tab:blue", 2: "tab:blue", 3: "tab:orange", 0: "0.6", 4: "k"}
    for ax, (cname, cam) in zip(axes, cameras.items()):
        st = ImageStrategy(p, cam)
        for key, col in (("TS", "tab:red"), ("BS", "tab:purple"), ("US", "tab:green"), ("DS", "k")):
            for k, (cx, cy) in enumerate(S.curves(n=400, extent=ext)[key]):
                ax.plot(*cam.project_state(cx, cy), color=col, lw=1.4, label=key if k == 0 else None)
        a = np.linspace(0, 2 * math.pi, 400)
        ax.plot(*cam.project_state(p.l * np.sin(a), p.l * np.cos(a)), color="0.4", lw=1, label="capture circle")
        xb, yb = cam.project_state(X, Y)
        d = st.decide(xb, yb)
        ax.scatter(xb, yb, s=2, c=[colors[int(v)] for v in d.region], alpha=0.6, rasterized=True)
        ax.scatter([], [], s=8, c="tab:blue", label="detection: straight ($R_S$)")
        ax.scatter([], [], s=8, c="tab:orange", label="detection: rotate ($R_R$)")
        ax.scatter([], [], s=8, c="0.6", label="detection: captured")
        ax.set_aspect("equal")
        ax.set_xlabel(r"$\bar x$ (image plane)")
        ax.set_ylabel(r"$\bar y$ (image plane)")
        ax.set_title(f"{cname}: $\\xi={cam.xi:.3g}$, $\\psi={cam.psi:.3g}$, $z_0={cam.z0:.3g}$")
    _legend_below(fig, axes[0], ncols=4)
    return fig


def image_robustness_figure(data: RobustnessCurves) -> Figure:
    """Misclassification against pixel noise; closed-loop capture against noise; capture and usable frames against
    the detection probability (the one-point and seven-point counts, and the measured capture where given).

    Drawn at the report's text width (2 x 2: three panels and one legend for all of them, fonts of 8 pt).
    """
    curves, exact_rows, fixed_rows = data.curves, data.exact_rows, data.fixed_rows
    with plt.rc_context({"font.size": 8, "legend.fontsize": 8, "axes.titlesize": 8.5, "axes.labelsize": 8,
                         "xtick.labelsize": 8, "ytick.labelsize": 8}):
        fig, axes = plt.subplots(2, 2, figsize=(6.6, 6.0))
        (ax, ax2), (ax3, lax) = axes
        for (cname, c), col in zip(curves.items(), ("tab:blue", "tab:red")):
            rows = [r for r in c["rows"] if r["sigma_px"] > 0]
            s = [r["sigma_px"] for r in rows]
            ax.loglog(s, [max(r["misclassification_rate"], 1e-7) for r in rows], "o-", ms=3, color=col,
                      label=f"(a) {cname}: misclassified")
            ax.loglog(s, [max(r["fraction_within_2_sigma_of_a_boundary"], 1e-7) for r in rows], "--", color=col,
                      label=f"(a) {cname}: within 2 sigma of a boundary")
        ax.set_xlabel("pixel noise sigma (px)")
        ax.set_ylabel("fraction of states")
        ax.set_title("(a) single decisions")
        for lab in dict.fromkeys(row["pursuer"] for row in fixed_rows):
            rows = [r for r in fixed_rows if r["pursuer"] == lab]
            ax2.plot([r["sigma_px"] for r in rows], [r["captured"] / r["games"] for r in rows], "o-", ms=3,
                     label=f"(b) fixed-step loop: {lab}")
        if exact_rows:
            cap = [r.get("captured", r.get("endings", {}).get("captured", 0)) for r in exact_rows]
            games = [r.get("games", sum(r.get("endings", {}).values())) for r in exact_rows]
            ax2.plot([r["sigma_px"] for r in exact_rows], [c_ / max(g, 1) for c_, g in zip(cap, games)], "ks--", ms=3,
                     label="(b) exact simulator: law")
        ax2.set_xlabel("pixel noise sigma (px)")
        ax2.set_ylabel("fraction of games captured")
        ax2.set_ylim(-0.05, 1.05)
        ax2.set_title("(b) closed loop vs Gamma_P(Ve_max)")
        if data.count:
            q = np.linspace(0, 1, 101)
            ax3.plot(q, q, color="0.4", lw=1, label="(c) usable frame, one point: p")
            ax3.plot(q, q ** 7, color="0.4", lw=1, ls=":", label="(c) usable frame, seven points: p^7")
        for indep, mk in ((True, "o-"), (False, "s--")):
            rows = [r for r in data.miss_rows if (r["mean_burst"] is None) == indep]
            if rows:
                what = "independent misses" if indep else f"bursts of mean {rows[0]['mean_burst']:g} frames"
                ax3.plot([r["detection_p"] for r in rows], [r["captured"] / r["games"] for r in rows], mk, ms=3,
                         label=f"(c) captured, hold on a miss ({what})")
        ax3.set_xlabel("detection probability p of a frame")
        ax3.set_ylabel("probability or fraction of games")
        ax3.set_xlim(0, 1.02)
        ax3.set_ylim(-0.05, 1.05)
        ax3.set_title("(c) missed detections (occlusion)")
        handles, labels = [], []
        for a in (ax, ax2, ax3):
            h, lab = a.get_legend_handles_labels()
            handles += h
            labels += lab
        lax.axis("off")
        lax.legend(handles, labels, loc="center", frameon=False, fontsize=8)
        fig.tight_layout()
    return fig


def _hji_box(p: GameParameters, speed: float, n: int = 161):
    from verify.paper.game import hji
    _, _, x_s, y_s, _ = hji.reference_domain(p, speed)
    X, Y = np.meshgrid(np.linspace(0, x_s, n), np.linspace(0, y_s, int(n * y_s / x_s)), indexing="xy")
    return X, Y, x_s, y_s


def hji_gap_figure(p: GameParameters, study: HjiFields) -> Figure:
    """Quadrant I: the extrapolated HJI capture time minus the synthesis's ``V``, with the contours where the gap is
    one and three HJI error bars, over the partition ``P(speed)``."""
    from verify.paper.game import Synthesis, hji
    speed, fields = study.speed, study.fields
    X, Y, x_s, y_s = _hji_box(p, speed)
    F = Synthesis.from_params(p, speed=speed).value(X, Y)
    value, error, _ = hji.group_extrapolation(hji.extrapolate(fields, X, Y), F.family)  # as value-hji: family orders
    gap = np.where(np.hypot(X, Y) > p.l, value - F.V, np.nan)
    fig, ax = _square(height=min(1.4 + 3.4 * y_s / x_s, 6.0))
    lim = float(np.nanpercentile(np.abs(gap), 99)) or 1e-3
    # rasterized: as vector PDF the 161 x 161 mesh is 26k paths and took seconds to write
    pc = ax.pcolormesh(X, Y, gap, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto", rasterized=True)
    cb = fig.colorbar(pc, ax=ax, shrink=0.8, location="bottom")
    cb.set_label(_time(p, r"gap $T_{\mathrm{HJI}} - V_{\mathrm{synthesis}}$ (extrapolated)"))
    z = np.abs(gap) / error
    ax.contour(X, Y, z, levels=[1.0], colors="0.35", linewidths=0.8, linestyles="--")
    ax.contour(X, Y, z, levels=[3.0], colors="k", linewidths=1.0)
    _draw_partition(ax, p, speed, "tab:green", f"P({speed:g})", y_s)
    ax.plot([], [], color="0.35", ls="--", lw=0.8, label="gap = 1 error bar")
    ax.plot([], [], color="k", lw=1.0, label="gap = 3 error bars")
    th = np.linspace(0, np.pi / 2, 100)
    ax.fill(np.r_[0, p.l * np.sin(th)], np.r_[0, p.l * np.cos(th)], color="0.85")
    ax.fill([], [], color="0.85", label="capture disc")
    ax.plot([], [], color="tab:green", lw=3, label="UP, US (thick)")
    ax.plot([], [], color="tab:green", lw=1.8, ls="--", label="BS (dashed)")
    ax.set_xlim(0, x_s)
    ax.set_ylim(0, y_s)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p, "(heading)"))
    _legend_right(fig, ax)
    ax.set_title(f"HJI value minus the paper's synthesis, $V_e = {speed:g}$")
    return fig


def hji_controls_figure(p: GameParameters, study: HjiFields) -> Figure:
    """Quadrant I: the pursuer's controls read from the HJI gradient (finest grid of ``study``) over the partition of Table 1."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    speed, field = study.speed, study.fields[-1]
    X, Y, x_s, y_s = _hji_box(p, speed, n=241)
    u1, u2 = field.pursuer_controls(X, Y)
    code = np.full(X.shape, np.nan)
    code[(u1 > 0) & (u2 > 0)] = 0
    code[u1 > u2] = 1
    code[u1 < u2] = 2
    code[(u1 < 0) & (u2 < 0)] = 3
    code[np.hypot(X, Y) <= p.l] = np.nan
    colors = ["#9ecae1", "#fdae6b", "#a1d99b", "#bcbddc"]
    names = ["straight", "rotate cw (toward +x)", "rotate ccw", "backward"]
    fig, ax = _square(height=min(0.8 + 3.6 * y_s / x_s, 6.0))
    ax.pcolormesh(X, Y, code, cmap=ListedColormap(colors), vmin=-0.5, vmax=3.5, shading="auto", rasterized=True)
    _draw_partition(ax, p, speed, "k", "Table 1", y_s)
    fig.legend(handles=[Patch(color=c, label=n) for c, n in zip(colors, names)] +
               [plt.Line2D([], [], color="k", label="Table 1: UP, TS, BS (dashed), US")], loc="outside right upper")
    ax.set_xlim(0, x_s)
    ax.set_ylim(0, y_s)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p, "(heading)"))
    ax.set_title(f"Pursuer controls from the HJI gradient, $h = {field.spec.h:g}$, $V_e = {speed:g}$")
    return fig


def value_bounds_axis_figure(p: GameParameters, data: AxisBounds) -> Figure:
    """Along the y-axis, both speeds: the lower bound, the HJI value with its error bar, the upper bound and the
    synthesis against ``y`` (``data.rows``: the evidence records of ``value-bounds`` with ``x == 0``)."""
    rows = data.rows
    speeds = sorted({r["speed"] for r in rows}, reverse=True)
    fig, axes = plt.subplots(1, len(speeds), figsize=(WIDTH, 3.9), squeeze=False, layout="constrained")
    for ax, sp_ in zip(axes[0], speeds):
        rr = sorted((r for r in rows if r["speed"] == sp_), key=lambda r: r["y"])
        yv = np.array([r["y"] for r in rr])
        get = lambda k: np.array([np.nan if r[k] is None else r[k] for r in rr], float)
        ax.plot(yv, get("synthesis"), "k-", lw=1.2, label="synthesis (paper)")
        ax.plot(yv, get("lower"), "v-", color="tab:blue", ms=4, label="lower: best straight line")
        ax.plot(yv, get("upper"), "^-", color="tab:red", ms=4, label="upper: HJI pursuer vs worst evader found")
        ax.errorbar(yv, get("hji"), yerr=get("hji_error"), fmt="o", color="tab:green", ms=3, capsize=2,
                    label="HJI (extrapolated)")
        ax.axvline(p.l * p.Vp_max / sp_, color="0.5", ls=":", lw=1)
        ax.text(p.l * p.Vp_max / sp_, ax.get_ylim()[1], " $y_c$", va="top", fontsize=8, color="0.4")
        ax.set_xlabel(_length("y", p, "on the axis ($x = 0$)"))
        ax.set_ylabel(_time(p))
        ax.set_title(f"$V_e = {sp_:g}$")
    _legend_below(fig, axes[0][0], ncols=2)
    return fig
