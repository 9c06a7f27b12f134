"""The claim atlas on dask.distributed: equal to serial runs, robust to a killed worker, cached, and strict on options."""
from __future__ import annotations

import os
from fractions import Fraction
from pathlib import Path
import re
import signal
import threading
import time

import numpy as np
import pytest

from verify.paper.atlas import (COARSE, HEADLINE, AtlasError, AtlasGrid, _primary, atlas_claims, draw_maps, map_data,
                                run_atlas, run_cell, status_counts)
from verify.cli import atlas_main
from verify.core import REGISTRY
from verify.core.io import ROOT
from verify.core.runner import code_hash, run_one
from verify.paper.params import DEFAULTS

#: cheap general claims with a key figure or a parameter-dependent verdict (one skips where the barrier closes)
CLAIMS = ("lemma-8", "theorem-5")
#: two rho_v by one rho_d (not square, so a transposed map is caught); the barrier closes at (0.9, 1.0) only
GRID = AtlasGrid.regular(2, 1, (0.2, 0.9), (1.0, 1.0))


#: the headline claims' grid: the paper's point and, at the paper's rho_d, a rho_v where the barrier closes
HEAD_GRID = AtlasGrid((DEFAULTS.rho_v, 0.9), (DEFAULTS.rho_d,))


def _verdicts(atlas):
    """What must not depend on the engine, the workers or the cache: per cell and claim, status, reason, methods and
    key figure."""
    return {(c["rho_v"], c["rho_d"], cid): (r["status"], r["reason"], r["methods"], r["key_figure"])
            for c in atlas["cells"] for cid, r in c["results"].items()}


@pytest.fixture(scope="module")
def engine():
    from verify.core.engine import DaskEngine
    with DaskEngine.local(2) as eng:
        yield eng


@pytest.fixture(scope="module")
def reference(engine, tmp_path_factory):
    cache = tmp_path_factory.mktemp("atlas-cache")
    atlas = run_atlas(GRID, CLAIMS, engine, cache_dir=cache, progress=False)
    return atlas, cache


@pytest.fixture(scope="module")
def headline(engine, tmp_path_factory):
    """The headline claims over :data:`HEAD_GRID`, and each one's full run at the paper's parameters (the pipeline's:
    parameter variants on), run beside the atlas on the same workers."""
    full = {cid: engine.client.submit(run_one, cid, DEFAULTS, True, None, jobs=1, key=f"full-{cid}", pure=False)
            for cid in HEADLINE}
    atlas = run_atlas(HEAD_GRID, HEADLINE, engine, cache_dir=tmp_path_factory.mktemp("headline-cache"), progress=False)
    return atlas, {cid: f.result() for cid, f in full.items()}


def test_the_grid_and_its_parameters():
    g = AtlasGrid.regular(10, 10)
    assert g.shape == (10, 10) and g.rho_v[0] == 0.1 and g.rho_v[-1] == 0.9 and g.rho_d[-1] == 1.0
    p = g.params(0.5, 0.75)
    assert (p.l, p.Vp_max, p.b, p.Ve_max, p.Ve) == (1.0, 1.0, 0.75, 0.5, 0.25)
    assert len(g.cells()) == 100


@pytest.mark.parametrize("kwargs, option", [
    (dict(n_v=0), "--grid"), (dict(n_d=2.5), "--grid"), (dict(rho_v=(0.0, 0.5)), "--rho-v"),
    (dict(rho_v=(0.5, 1.0)), "--rho-v"), (dict(rho_d=(0.5, 1.1)), "--rho-d"), (dict(rho_d=(0.8, 0.4)), "--rho-d"),
    (dict(ve_fraction=1.0), "--ve-fraction"), (dict(ve_fraction=-0.1), "--ve-fraction")])
def test_bad_grid_options_are_rejected_naming_the_option(kwargs, option):
    with pytest.raises(AtlasError, match=option):
        AtlasGrid.regular(**kwargs)


@pytest.mark.parametrize("argv, option", [
    (["--grid", "ten"], "--grid"), (["--grid", "0x3"], "--grid"), (["--rho-v", "0.5", "1.5"], "--rho-v"),
    (["--only", "eq-1"], "--only"), (["--only", "no-such-claim"], "--only"), (["--ve-fraction", "2"], "--ve-fraction"),
    (["--workers", "0"], "--workers"), (["--connect-timeout", "0"], "--connect-timeout"),
    (["--connect-timeout", "nan"], "--connect-timeout")])
def test_the_command_rejects_bad_options_without_a_traceback(argv, option, capsys, tmp_path):
    assert atlas_main(argv + ["--json", str(tmp_path / "a.json")]) == 2
    err = capsys.readouterr().err
    assert option in err and "Traceback" not in err
    assert not (tmp_path / "a.json").exists()


def test_an_unreachable_scheduler_fails_fast_with_a_clear_message(capsys, tmp_path):
    t0 = time.perf_counter()
    code = atlas_main(["--scheduler", "tcp://127.0.0.1:9", "--connect-timeout", "1", "--grid", "2x2", "--only",
                       "lemma-7", "--json", str(tmp_path / "a.json")])
    took = time.perf_counter() - t0
    err = capsys.readouterr().err
    assert code == 2 and "--scheduler" in err and "127.0.0.1:9" in err and "within 1 s" in err and "Traceback" not in err
    assert took < 30, f"took {took:.1f} s to give up"


def test_the_default_claims_are_general_and_the_heavy_ones_are_opt_in():
    ids = atlas_claims()
    assert ids and all(REGISTRY[c].general for c in ids)
    assert not {"value-hji", "theorem-4"} & set(ids)
    assert "eq-1" not in [c.id for c in REGISTRY if c.general]   # no parameter: nothing to map


@pytest.mark.slow
def test_an_atlas_equals_the_per_cell_serial_runs(reference, tmp_path):
    atlas, _ = reference
    code = code_hash()
    serial = {}
    for _i, _j, v, d in GRID.cells():
        p = GRID.params(v, d)
        for cid in CLAIMS:
            r = run_cell(cid, _primary(p), "quick", str(tmp_path / f"{v}-{d}"), None, code)
            serial[(v, d, cid)] = (r["status"], r["reason"], r["methods"], r["key_figure"])
    assert _verdicts(atlas) == serial
    assert len(atlas["cells"]) == 2 and atlas["timing"]["tasks"] == 4
    assert atlas["counts"] == status_counts(r[0] for r in serial.values())
    assert "error" not in atlas["counts"]
    # the barrier closes at (0.9, 1.0): theorem-5 assumes capture from everywhere and is skipped with the reason
    top = next(c for c in atlas["cells"] if c["rho_v"] == 0.9 and c["rho_d"] == 1.0)
    assert top["barrier_closes"] and top["results"]["theorem-5"]["status"] == "skipped"
    assert "barrier closes" in top["results"]["theorem-5"]["reason"]
    # the key figure is phi* in degrees, where theorem-5 ran
    ran = [c["results"]["theorem-5"]["key_figure"] for c in atlas["cells"] if not c["barrier_closes"]]
    assert all(k is not None and 0 < k < 90 for k in ran)
    m = map_data(atlas, "theorem-5")
    assert m.status.shape == GRID.shape == (2, 1) and m.value_name == "phi*"


def test_a_second_run_is_served_from_the_cache(engine, reference):
    atlas, cache = reference
    again = run_atlas(GRID, CLAIMS, engine, cache_dir=cache, progress=False)
    assert again["timing"]["cache_hits"] == again["timing"]["tasks"] == 4
    assert _verdicts(again) == _verdicts(atlas)


@pytest.mark.slow
def test_a_killed_worker_loses_no_result(engine, reference, tmp_path):
    atlas, _ = reference
    killed = []

    def kill_one_busy_worker():
        deadline = time.time() + 60
        while time.time() < deadline and not killed:
            busy = [w for w, tasks in engine.client.processing().items() if tasks]
            if busy:
                pid = engine.worker_pids()[busy[0]]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
                return
            time.sleep(0.05)

    killer = threading.Thread(target=kill_one_busy_worker, daemon=True)
    killer.start()
    again = run_atlas(GRID, CLAIMS, engine, cache_dir=tmp_path / "cache", progress=False)
    killer.join(5)
    assert killed, "no worker was busy to be killed"
    assert _verdicts(again) == _verdicts(atlas)
    assert "error" not in again["counts"]


def test_the_atlas_command_on_an_existing_cluster_writes_the_document_and_its_maps(engine, tmp_path):
    out, figs = tmp_path / "atlas.json", tmp_path / "figs"
    address = engine.cluster.scheduler_address
    assert atlas_main(["--grid", "2x2", "--only", "lemma-7", "--scheduler", address, "--json", str(out),
                       "--figures", str(figs), "--no-cache"]) == 0
    import json
    atlas = json.loads(out.read_text())
    assert atlas["kind"] == "claim-atlas" and atlas["schema"] == 1
    assert atlas["engine"]["scheduler"] == address and atlas["engine"]["workers"] == 2
    assert atlas["figures"] == {"lemma-7": "atlas-lemma-7.pdf"} and (figs / "atlas-lemma-7.pdf").is_file()
    assert atlas["claims"]["lemma-7"]["counts"] == {"certified": 4}


def test_the_report_shows_the_latest_atlas_and_says_when_there_is_none(reference, tmp_path):
    import json

    from verify.paper.atlas import draw_maps
    from verify.report.atlas import latest_atlas
    from verify.report.render import render_tex
    atlas, _ = reference
    figs = tmp_path / "figs"
    doc = dict(atlas, figures=draw_maps(atlas, figs))
    none = render_tex({"schema": 1, "claims": {}}, figs, tmp_path / "none.tex").read_text()
    assert "No claim atlas was found" in none and "\\section{The claim atlas}" not in none
    tex = render_tex({"schema": 1, "claims": {}}, figs, tmp_path / "a.tex", atlas=doc).read_text()
    assert "\\section{The claim atlas}" in tex and "atlas-theorem-5.pdf" in tex
    assert "2\\,$\\times$\\,1" in tex and "certified in 2 of 2 cells" in tex   # lemma-8 holds at every cell:
    assert "atlas-lemma-8.pdf" not in tex    # a uniform map (one status, no key figure) is that sentence, not drawn
    # the latest finished atlas wins, whichever file holds it
    old = dict(doc, finished="2000-01-01T00:00:00+00:00", depth="thorough")
    (tmp_path / "atlas.json").write_text(json.dumps(old))
    (tmp_path / "atlas-coarse.json").write_text(json.dumps(doc))
    assert latest_atlas([tmp_path / "atlas.json", tmp_path / "atlas-coarse.json"])["depth"] == "quick"
    (tmp_path / "atlas-coarse.json").write_text("[]")   # not an atlas: passed over
    assert latest_atlas([tmp_path / "atlas.json", tmp_path / "atlas-coarse.json"])["depth"] == "thorough"


def test_a_corrected_statement_runs_after_its_claim_in_the_same_cell(engine, tmp_path):
    """Tasks of one cell keep the claims' run_after order (the engine's dependencies); at the paper's point the
    statuses are the pipeline's: lemma-10 refuted, its corrected statement certified."""
    grid = AtlasGrid.regular(1, 1, (0.6, 0.6), (0.75, 0.75))
    atlas = run_atlas(grid, ("lemma-10-corrected", "lemma-10"), engine, cache_dir=tmp_path / "c", progress=False)
    res = atlas["cells"][0]["results"]
    assert res["lemma-10"]["status"] == "refuted" and res["lemma-10-corrected"]["status"] == "certified"


# ----- defects the 10 x 10 atlas found, each reproduced at its cell ----------------------------------------------
def _method(claim_id, rho_v, rho_d, name):
    from verify.core.runner import run_one
    rec = run_one(claim_id, AtlasGrid.regular(10, 10).params(rho_v, rho_d), True, None, jobs=1)   # no figures
    return rec, {m["name"]: m for m in rec["methods"]}[name]


def test_corollary_1_is_not_undecided_by_an_uncaptured_start_beside_faster_games():
    """(0.3667, 1.0): 13 of 14 degrading-evader games showed a faster capture and one ended 'undefined'; the existence
    statement stands on the 13 (it was failed)."""
    from verify.core import Context, Outcome
    from verify.paper.claims.section5 import _degrading_evader
    p = AtlasGrid.regular(10, 10).params(0.3667, 1.0)
    out = Outcome()
    _degrading_evader(out, p, Context(params=p, quick=True, jobs=1, figure_dir=Path("/tmp/atlas-regression")))
    (m,) = [m for m in out.methods if m.name == "degrading-evader"]   # the method alone (the claim runs it as is)
    assert m.status == "verified" and "not captured (ended by" in m.detail, m.detail


def test_table_1_compares_the_finite_difference_residual_relative_to_the_gradient():
    """(0.2778, 0.9): next to the usable part |grad V| ~ 65 and the central difference's residual 1.2e-4 (the costate's
    is 4e-15); relative to 1 + |grad V| Vp it is 2e-6 (the method was failed on the absolute 1e-4)."""
    rec, m = _method("table-1", 0.2778, 0.9, "synthesis")
    assert m["status"] == "verified" and "relative to 1 + |grad V| Vp" in m["detail"], m["detail"]
    res = rec["evidence"]["synthesis"]
    assert res["main_equation_residual_with_finite_difference_gradient_max"] > 1e-4   # the absolute figure is unchanged
    assert res["main_equation_residual_with_finite_difference_gradient_relative_to_1_plus_grad_V_Vp_max"] < 1e-5


def test_an_atlas_cell_is_about_its_own_parameters_only():
    """partition-ocp and value-hji add two parameter sets of their own; in the atlas (variants off) they do not, and
    the cache keeps the two kinds of run apart."""
    from verify.paper.claims._common import variant_parameters
    from verify.paper.params import DEFAULTS
    from verify.core import Context
    from verify.core.runner import RunConfig, _cache_key
    assert Context(params=DEFAULTS).variants and len(variant_parameters(DEFAULTS)) == 3
    a = _cache_key(REGISTRY["partition-ocp"], RunConfig(params=DEFAULTS, quick=True))
    b = _cache_key(REGISTRY["partition-ocp"], RunConfig(params=DEFAULTS, quick=True, variants=False))
    assert a != b
    # the key figure reads the run's own set (0), not the others' rows
    rows = [{"params": 0, "stratum": "III", "gap": 0.01}, {"params": 1, "stratum": "III", "gap": 0.5},
            {"params": 0, "stratum": "II", "gap": 0.9}]
    assert REGISTRY["partition-ocp"].key_figure.value({"rows_by_state": rows}, DEFAULTS) == 0.01


# ----- the headline findings: the universal-surface excess, Theorem 5's wedge, the stall of Table 1's feedback -----------
def _cell(atlas, rho_v):
    return next(c for c in atlas["cells"] if c["rho_v"] == rho_v)


def test_the_coarse_atlas_maps_the_headline_claims_by_their_key_figures():
    assert COARSE[:len(HEADLINE)] == HEADLINE and set(HEADLINE) <= set(atlas_claims())   # cheap and general
    assert all(REGISTRY[c].key_figure is not None for c in HEADLINE)


def test_the_paper_cell_shows_each_headline_claims_own_key_figure(headline):
    """At the paper's point the atlas's key figure is the full claim's (the pipeline's run, variants on), read by the
    same reader from the same check; the statuses are the catalogue's."""
    atlas, full = headline
    res = _cell(atlas, DEFAULTS.rho_v)["results"]
    for cid in HEADLINE:
        want = REGISTRY[cid].key_figure.value(full[cid]["evidence"], DEFAULTS)
        assert want is not None and res[cid]["key_figure"] == pytest.approx(want, rel=1e-9), cid
        assert res[cid]["status"] == full[cid]["status"] == str(REGISTRY[cid].expected_for("quick")), cid


def test_the_headline_figures_are_positive_exactly_where_the_finding_holds(headline):
    """universal-surface: a gain > 0 where refuted (each refuting state's line beats radial flight). theorem-5: phi* > 0
    exactly where refuted. table-1: the stall band where its certificate is proven (every open cell), none where the
    barrier closes, with the skip's reason, as the certificate itself says there."""
    from verify.paper.certify.stall import us_band_certificate
    atlas, full = headline
    ran = [c for c in atlas["cells"] if not c["barrier_closes"]]
    assert ran and len(ran) < len(atlas["cells"])
    for c in ran:
        r = c["results"]
        assert r["universal-surface"]["status"] != "refuted" or r["universal-surface"]["key_figure"] > 0
        assert (r["theorem-5"]["key_figure"] > 0) == (r["theorem-5"]["status"] == "refuted")
    band = full["table-1"]["evidence"]["feedback_stall"]
    assert band["proven"] and band["phi0_deg"] == _cell(atlas, DEFAULTS.rho_v)["results"]["table-1"]["key_figure"] > 0
    assert band["R1_float"] > float(Fraction(band["y_c"]))   # the band lies beyond the US's start (Lemma 5)
    closed = next(c for c in atlas["cells"] if c["barrier_closes"])
    for cid in HEADLINE:
        r = closed["results"][cid]
        assert r["status"] == "skipped" and r["key_figure"] is None and "barrier closes" in r["reason"], cid
    assert not us_band_certificate(HEAD_GRID.params(closed["rho_v"], closed["rho_d"]))["proven"]


#: the report's text width (points): A4 (21 cm) less the margins of proof-check.tex.j2's geometry
_GEOMETRY = (ROOT / "reports" / "templates" / "proof-check.tex.j2").read_text()
TEXT_WIDTH_PT = (21.0 - 2 * float(re.search(r"margin=([0-9.]+)cm", _GEOMETRY).group(1))) / 2.54 * 72


def _smallest_printed_font(fig, pdf) -> float:
    """The smallest text of ``fig`` (points) once the report scales its PDF to a map's minipage (0.49 of the text
    width; a mathtext sub- or superscript at 0.7 of its text's size)."""
    from matplotlib.text import Text
    width = float(re.search(rb"/MediaBox \[ *0 0 ([0-9.]+)", pdf.read_bytes()).group(1))
    scale = 0.49 * TEXT_WIDTH_PT / width
    sizes = [t.get_fontsize() * (0.7 if re.search(r"\$[^$]*[_^]", t.get_text()) else 1.0)
             for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    return min(sizes) * scale


def test_the_headline_maps_are_drawn_readable_and_shown_first(headline, tmp_path):
    import matplotlib.pyplot as plt
    from matplotlib.collections import PathCollection

    from verify.paper.figures import atlas_map_figure
    from verify.report.render import render_tex
    atlas, _ = headline
    template = (ROOT / "reports" / "templates" / "atlas.tex.j2").read_text()
    assert "\\begin{minipage}[t]{0.49\\linewidth}" in template and "\\reportfigure[width=\\linewidth]" in template
    files = draw_maps(atlas, tmp_path / "figs")
    for cid in HEADLINE:
        m = map_data(atlas, cid)
        assert m.has_values and (tmp_path / "figs" / files[cid]).is_file()
        fig = atlas_map_figure(m)
        try:
            ax, cbar = fig.axes[0], fig.axes[1]
            assert cbar.get_ylabel() == f"{m.value_name} [{m.value_unit}]"
            # one hatched cell per cell without a value (the skipped one), every cell a status marker
            assert sum(bool(p.get_hatch()) for p in ax.patches) == int((~np.isfinite(m.value)).sum()) == 1
            assert sum(len(c.get_offsets()) for c in ax.collections if isinstance(c, PathCollection)) == m.status.size
            assert _smallest_printed_font(fig, tmp_path / "figs" / files[cid]) >= 6.0
        finally:
            plt.close(fig)
    tex = render_tex({"schema": 1, "claims": {}}, tmp_path / "figs", tmp_path / "a.tex",
                     atlas=dict(atlas, figures=files)).read_text()
    assert "\\paragraph{The headline findings.}" in tex
    at = [tex.index(f"atlas-{cid}.pdf") for cid in HEADLINE]
    assert at == sorted(at)
    assert "No key figure in 1 cell(s) (hatched): skipped" in tex
