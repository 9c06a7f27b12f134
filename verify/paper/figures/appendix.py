"""Figures of Appendix A: Theorem 4's phase diagram over (rho_v, rho_d) (Lemma 7: where the barrier closes).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from verify.paper.params import GameParameters
from verify.paper.figures.style import _legend_right, _square

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["PhaseDiagram", "phase_diagram_figure"]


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
