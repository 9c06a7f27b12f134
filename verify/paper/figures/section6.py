"""Figures of Section 6: the radial map of the unified camera (Lemma 3), the roots of the quartic on two rays (Fig. 10,
Observation 6.2), the mirror projection (Fig. 8), the partition seen in the image, and the image law's robustness to
pixel noise.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
import sympy as sp

from derivations.camera import radial_map, xi_unit
from derivations.quartic import eliminate_s
from derivations.symbols import psi, r, x, y, z0
from verify.paper.game.partition import Partition
from verify.paper.game.surfaces import SingularSurfaces, quartic_positive_roots
from verify.paper.image.mirrors import HyperbolicMirror, ParabolicMirror, fit_scale
from verify.paper.image.projection import UnifiedCamera
from verify.paper.image.strategy import ImageStrategy
from verify.paper.params import GameParameters
from verify.paper.figures.style import MAX_HEIGHT, WIDTH, _legend_below, _legend_right, _length, _numeric, _square

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["RobustnessCurves", "radial_map_figure", "fig10_roots_figure", "fig8_mirror_projection_figure",
           "image_partition_figure", "image_robustness_figure"]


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


def fig10_roots_figure(p: GameParameters) -> Figure:
    """Fig. 10 and Observation 6.2: the TS, the zero set of (A.2), and the roots of ``F_phi`` on two rays."""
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


def fig8_mirror_projection_figure(p: GameParameters, cameras=None, samples: int = 12, seed: int = 8) -> Figure:
    """Fig. 8: the critical curves (UP, TS, BS, US, DS) of the reduced space projected by a parabolic and a hyperbolic mirror.

    ``cameras`` is a list of ``(title, UnifiedCamera, Mirror)``; by default the printed parabolic
    entry ``(d_fv, d, a) = (0.1, 0.3, 0.5)`` and the hyperbolic entry ``(0.1, 0.3, 0.5)``. A few
    random evader detections are drawn where the unified model puts them (dots, coloured by the
    control region) and where the ray-traced mirror puts them, divided by the fitted scale (crosses).
    """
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
    fig, axes = plt.subplots(1, len(cameras), figsize=(WIDTH, min(1.6 + WIDTH / max(len(cameras), 2), MAX_HEIGHT)), squeeze=False,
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
    S = SingularSurfaces.from_params(p)
    fig, axes = plt.subplots(1, len(cameras), figsize=(WIDTH, min(1.5 + WIDTH / max(len(cameras), 2), MAX_HEIGHT)), squeeze=False,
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
        fig, axes = plt.subplots(2, 2, figsize=(WIDTH, MAX_HEIGHT))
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
        ax2.set_title(r"(b) closed loop vs $\Gamma_{P(V_e^{\max})}$")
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
