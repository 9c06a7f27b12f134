"""Figures drawn from the derivations (vector PDF for the report, PNG beside it).

Each function takes the parameters and the figure directory and returns the file name
(relative to that directory) of the PDF it wrote. Nothing here re-derives a formula:
the curves are the SymPy results of :mod:`derivations`, lambdified.
"""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import sympy as sp  # noqa: E402

from derivations.camera import radial_map, xi_unit  # noqa: E402
from derivations.paths import barrier, retro_path, transition_surface  # noqa: E402
from derivations.quartic import eliminate_s  # noqa: E402
from derivations.symbols import Ve, Vp, b, l, psi, r, rho_v, s, tau, x, y, z0  # noqa: E402
from .params import GameParameters  # noqa: E402

__all__ = ["save", "singular_surfaces_figure", "radial_map_figure"]


def save(fig, figure_dir: Path, name: str) -> str:
    """Write ``name.pdf`` and ``name.png``; return ``name.pdf``."""
    figure_dir = Path(figure_dir)
    figure_dir.mkdir(parents=True, exist_ok=True)
    fig.savefig(figure_dir / f"{name}.pdf", bbox_inches="tight")
    fig.savefig(figure_dir / f"{name}.png", dpi=150, bbox_inches="tight")
    plt.close(fig)
    return f"{name}.pdf"


def _numeric(p: GameParameters) -> dict:
    return {l: p.l, b: p.b, Vp: p.Vp_max, Ve: p.Ve_max, rho_v: p.rho_v}


def singular_surfaces_figure(p: GameParameters, figure_dir: Path, name: str = "surfaces_q1") -> str:
    """Quadrant I: UP, the straight paths, the TS (Eq. (9)), the barrier, the US, and the zero set of (A.2)."""
    num = _numeric(p)
    T, B, P = transition_surface(), barrier(), retro_path()
    fx = sp.lambdify(s, T.x.subs(num), "numpy")
    fy = sp.lambdify(s, T.y.subs(num), "numpy")
    fig, ax = plt.subplots(figsize=(5.6, 5.6))
    th = np.linspace(0, math.pi / 2, 200)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), color="0.6", lw=1, label="terminal circle")
    up = np.linspace(0, p.S, 100)
    ax.plot(p.l * np.sin(up), p.l * np.cos(up), "k", lw=3, label="UP ($|s|<S$)")
    # a few straight retro-time paths, each until it meets the y-axis or switches (Lemmas 8-9)
    px = sp.lambdify((s, tau), P.forward[0].subs(num), "numpy")
    py = sp.lambdify((s, tau), P.forward[1].subs(num), "numpy")
    tau_c = p.l / p.Ve_max
    for sv in np.linspace(0.05, p.S, 9):
        tau_s = p.b * math.cos(sv) / (p.Vp_max * math.sin(sv))
        tt = np.linspace(0, min(tau_c, tau_s), 50)
        ax.plot(px(sv, tt), py(sv, tt), color="tab:gray", lw=0.6, ls=":")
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
    ax.set_xlabel("$x$")
    ax.set_ylabel("$y$")
    ax.set_title(f"Singular surfaces, quadrant I ($\\rho_v={p.rho_v:g}$, $\\rho_d={p.rho_d:g}$)")
    ax.legend(loc="upper right", fontsize=7)
    return save(fig, figure_dir, name)


def radial_map_figure(figure_dir: Path, name: str = "radial_map") -> str:
    """``g(r)`` of Lemma 3 for several ``(xi, psi)``, both signs of ``xi + psi``; ``z0 = -1``."""
    g = radial_map().g
    fig, ax = plt.subplots(figsize=(5.2, 3.4))
    rr = np.linspace(0, 6, 300)
    for xv, pv in [(1.0, 1.0), (1.0, 0.2), (0.6, 0.5), (0.24, -0.73)]:
        f = sp.lambdify(r, g.subs({xi_unit: xv, psi: pv, z0: -1}), "numpy")
        ax.plot(rr, f(rr) * np.ones_like(rr), label=f"$\\xi={xv:g},\\ \\psi={pv:g}$")
    ax.axhline(0, color="0.5", lw=0.5)
    ax.set_xlabel("$r$")
    ax.set_ylabel("$g(r)$")
    ax.set_title("Lemma 3: $g$ increases iff $\\xi+\\psi>0$ ($z_0=-1$)")
    ax.legend(fontsize=7)
    return save(fig, figure_dir, name)
