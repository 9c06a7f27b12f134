"""The figure functions only draw: each returns a Figure and writes nothing; the check context saves it."""
from __future__ import annotations

import math
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from verify.paper import figures as F  # noqa: E402
from verify.paper.params import DEFAULTS  # noqa: E402
from verify.core import Context, Status  # noqa: E402


def _trajectory(x0: float, y0: float, n: int = 20):
    from verify.paper.game.play import Trajectory
    t = np.linspace(0.0, 1.0, n)
    x, y = x0 * (1 - 0.3 * t), y0 * (1 - 0.3 * t)
    return Trajectory(t=list(t), x=list(x), y=list(y), Px=list(t), Py=list(0.5 * t), theta=list(0 * t),
                      Ex=list(t + x), Ey=list(0.5 * t + y), u1=list(1 + 0 * t), u2=list(1 + 0 * t))


def _phase_diagram(p):
    rv, rd = np.meshgrid(np.linspace(0.02, 0.98, 21), np.linspace(0.02, 0.98, 21))
    return F.phase_diagram_figure(p, F.PhaseDiagram(rv, rd, rd > np.sqrt(1 - rv**2) / rv**2))


def _omega(p):
    n, ext = 12, 3.0 * p.l
    g = (np.arange(n) + 0.5) / n * ext
    X, Y = np.meshgrid(g, g)
    saved = np.where(np.hypot(X, Y) > 1.5 * p.l, 0.1 * X, np.nan)
    return F.omega_map_figure(p, F.OmegaMaps(((p.Ve, saved), (0.5 * (p.Ve + p.Ve_max), 0.5 * saved)), ext))


def _cycle(p):
    s = np.linspace(0.0, 1.0, 15)
    q, q2 = (0.9, 0.7), (0.95, 0.75)
    c2 = (q[0] + 0.05 * s, q[1] + 0.05 * s + 0.01 * np.sin(math.pi * s))
    c1 = (q2[0] - 0.05 * s, q2[1] - 0.05 * s)
    real = {"Px": np.cos(s), "Py": np.sin(s), "Ex": 2 * np.cos(s), "Ey": 2 * np.sin(s)}
    data = F.CycleDrawing(c2=c2, c1=c1, q=q, q2=q2, capture=(q[0] * (1 - s), q[1] * (1 - s)), realistic=real,
                          realistic_title="realistic space, a few periods", others=((c1[0], c1[1], "another orbit"),))
    return F.lemma2_cycle_figure(p, data)


def _robustness(p):
    rows = [{"sigma_px": s, "misclassification_rate": 1e-3 * s, "fraction_within_2_sigma_of_a_boundary": 2e-3 * s}
            for s in (0.0, 0.5, 1.0, 2.0)]
    exact = [{"sigma_px": s, "sliding": k, "endings": {"captured": 4 - k, "sliding": k}} for k, s in enumerate((0.0, 1.0, 2.0))]
    fixed = [{"pursuer": lab, "sigma_px": s, "captured": 3, "games": 4} for lab in ("image", "state") for s in (0.0, 1.0, 2.0)]
    return F.image_robustness_figure(F.RobustnessCurves({"parabolic": {"rows": rows}, "hyperbolic": {"rows": rows}},
                                                        exact, fixed))


def _axis_bounds(p):
    rows = [{"speed": v, "y": y, "synthesis": y / (p.Vp_max - v), "lower": 0.9 * y, "upper": 1.2 * y,
             "hji": None if k == 0 else y, "hji_error": None if k == 0 else 0.01}
            for v in (p.Ve_max, p.Ve) for k, y in enumerate((1.5, 2.0, 3.0))]
    return F.value_bounds_axis_figure(p, F.AxisBounds(tuple(rows)))


def _hji_controls(p):
    # a stand-in for the finest CaptureTimeField: the figure only reads its controls and its grid step
    field = SimpleNamespace(spec=SimpleNamespace(h=0.05),
                            pursuer_controls=lambda X, Y: (np.ones_like(X), np.where(X > 1.0, -1.0, 1.0)))
    return F.hji_controls_figure(p, F.HjiFields(p.Ve_max, (field,)))


def _image_partition(p):
    from verify.paper.image.projection import UnifiedCamera
    return F.image_partition_figure(p, {"parabolic": UnifiedCamera.parabolic(0.1, 0.3, 0.5)}, detections=200)


def _atlas_map(p):
    rv, rd = (0.1, 0.5, 0.9), (0.2, 0.6, 1.0)
    status = np.array([["certified", "refuted", "skipped"], ["verified", "failed", "skipped"],
                       ["error", "refuted", ""]], dtype=object)
    value = np.array([[0.1, 0.2, np.nan], [0.3, 0.5, np.nan], [np.nan, 0.9, np.nan]])
    return F.atlas_map_figure(F.AtlasMap("theorem-5", "State-feedback controls", rv, rd, status, value, "phi*", "deg",
                                         (p.rho_v, p.rho_d), 0.5, {str(s): s.colour for s in Status}))


CASES = {
    "singular_surfaces_figure": lambda p: F.singular_surfaces_figure(p),
    "radial_map_figure": lambda p: F.radial_map_figure(),
    "phase_diagram_figure": _phase_diagram,
    "partition_figure": lambda p: F.partition_figure(p),
    "two_partitions_figure": lambda p: F.two_partitions_figure(p),
    "fig10_roots_figure": lambda p: F.fig10_roots_figure(p),
    "regions_figure": lambda p: F.regions_figure(p),
    "value_function_figure": lambda p: F.value_function_figure(p),
    "ocp_trajectories_figure": lambda p: F.ocp_trajectories_figure(
        p, F.OcpTrajectories(((np.linspace(0.5, 1.5, 10), np.linspace(2.0, 1.2, 10), ""),
                              (np.linspace(-2.0, -1.1, 8), np.linspace(0.5, 0.2, 8), "")))),
    "theorem1_figure": lambda p: F.theorem1_figure(p, F.Theorem1Plays(_trajectory(*p.q1), _trajectory(*p.q1, n=30))),
    "omega_map_figure": _omega,
    "lemma2_cycle_figure": _cycle,
    "fig8_mirror_projection_figure": lambda p: F.fig8_mirror_projection_figure(p),
    "image_partition_figure": _image_partition,
    "image_robustness_figure": _robustness,
    "hji_controls_figure": _hji_controls,
    "value_bounds_axis_figure": _axis_bounds,
    "players_table_figure": lambda p: F.players_table_figure(p, F.PlayersTable((
        {"x": 0.0, "y": 2.0, "paper V_s": 2.5, "V*": 2.6155, "lower": 2.574, "upper": 2.6155,
         "paper's pursuer vs the strongest evader found": None, "paper's evader vs the strongest pursuer found": 2.617,
         "corrected vs corrected": 2.6172},
        {"x": 1.0, "y": 1.7, "paper V_s": 3.58, "V*": 3.76, "lower": 3.7, "upper": None,
         "paper's pursuer vs the strongest evader found": 4.1, "paper's evader vs the strongest pursuer found": 3.76,
         "corrected vs corrected": 3.761}), 8.3, 0.004)),
    "atlas_map_figure": _atlas_map,
}
# drawn only from real HJI solves (three grids, Richardson extrapolation): covered by the pipeline's run
HEAVY = {"hji_gap_figure"}


def test_every_figure_function_is_tested_or_listed_heavy():
    funcs = {n for n in F.__all__ if n.endswith("_figure")}
    assert funcs == set(CASES) | HEAVY


@pytest.mark.parametrize("name", sorted(CASES))
def test_figure_function_returns_a_figure_and_writes_nothing(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    saved = []
    monkeypatch.setattr(Figure, "savefig", lambda self, *a, **k: saved.append(a))
    fig = CASES[name](DEFAULTS)
    try:
        assert isinstance(fig, Figure)
        assert fig.axes, "the figure has no axes"
        assert not saved, "a figure function saved its figure"
        assert list(tmp_path.iterdir()) == []
    finally:
        plt.close(fig)


def test_context_save_figure_writes_pdf_and_png(tmp_path):
    ctx = Context(params=DEFAULTS, quick=True, figure_dir=tmp_path / "figs")
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    assert ctx.save_figure(fig, "demo", "A diagonal line.") == {"file": "demo.pdf", "caption": "A diagonal line."}
    assert sorted(f.name for f in (tmp_path / "figs").iterdir()) == ["demo.pdf", "demo.png"]
    assert all((tmp_path / "figs" / f).stat().st_size > 0 for f in ("demo.pdf", "demo.png"))
    assert not plt.fignum_exists(fig.number), "save_figure leaves the figure open"


@pytest.mark.parametrize("caption", ["", "   ", "demo", "demo.pdf"])
def test_a_file_name_is_not_a_caption(tmp_path, caption):
    ctx = Context(params=DEFAULTS, quick=True, figure_dir=tmp_path / "figs")
    fig, ax = plt.subplots()
    with pytest.raises(ValueError, match="caption"):
        ctx.save_figure(fig, "demo", caption)
    plt.close(fig)


# ----- legibility at the report's size --------------------------------------------------------------
# The report includes figures at the text width (6.69 in) and at most 0.6 of the text height (6.07 in).
TEXT_WIDTH, MAX_HEIGHT, MIN_FONT = 6.69, 6.07, 8.0
# figures not yet drawn at the report's size (expected to fail until they are); none at present
NOT_YET_LEGIBLE: set[str] = set()


def _legibility_problems(fig) -> list[str]:
    """What makes a figure illegible in the report: too small fonts once scaled, missing labels, legends, colour-bar labels."""
    from matplotlib.text import Text
    fig.canvas.draw()
    box = fig.get_tightbbox(fig.canvas.get_renderer())
    scale = min(1.0, TEXT_WIDTH / box.width, MAX_HEIGHT / box.height)
    problems = []
    small = sorted({round(t.get_fontsize() * scale, 1) for t in fig.findobj(Text)
                    if t.get_visible() and t.get_text().strip() and t.get_fontsize() * scale < MIN_FONT - 1e-6})
    if small:
        problems.append(f"fonts {small} pt at the printed scale {scale:.2f} ({box.width:.1f} x {box.height:.1f} in)")
    has_fig_legend = bool(fig.legends)
    for ax in fig.axes:
        if getattr(ax, "_colorbar", None) is not None:
            if not (ax.get_xlabel() or ax.get_ylabel()):
                problems.append("a colour bar without a label")
            continue
        if not ax.axison:
            continue
        if not (ax.get_xlabel() and ax.get_ylabel()) and not (ax.get_xlabel() and ax.get_shared_y_axes().get_siblings(ax)[1:]):
            problems.append(f"axes {ax.get_title()!r} without both axis labels")
        labelled = [h for h in ax.get_legend_handles_labels()[1] if not h.startswith("_")]
        if len(labelled) > 1 and ax.get_legend() is None and not has_fig_legend \
                and not any(a.get_legend() is not None for a in fig.axes if not a.axison):
            problems.append(f"axes {ax.get_title()!r}: {len(labelled)} series and no legend")
    return problems


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.xfail(reason="not yet drawn at the report's size"))
                                  if n in NOT_YET_LEGIBLE else n for n in sorted(CASES)])
def test_figure_is_legible_at_the_text_width(name):
    """Every figure: fonts >= 8 pt at the size the report prints it, labelled axes, a legend for several series,
    labelled colour bars."""
    fig = CASES[name](DEFAULTS)
    try:
        assert _legibility_problems(fig) == []
    finally:
        plt.close(fig)


def test_legibility_check_catches_an_illegible_figure():
    fig, ax = plt.subplots(figsize=(14, 5))
    ax.plot([0, 1], [0, 1], label="a")
    ax.plot([0, 1], [1, 0], label="b")
    im = ax.imshow(np.eye(3), aspect="auto", extent=(0, 1, 0, 1))
    fig.colorbar(im, ax=ax)
    problems = _legibility_problems(fig)
    plt.close(fig)
    assert any("fonts" in p for p in problems) and any("axis labels" in p for p in problems)
    assert any("no legend" in p for p in problems) and any("colour bar" in p for p in problems)
