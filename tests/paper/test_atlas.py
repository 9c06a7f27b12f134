"""The claim atlas on dask.distributed: equal to serial runs, robust to a killed worker, cached, and strict on options."""
from __future__ import annotations

import os
from pathlib import Path
import signal
import threading
import time

import pytest

from verify.paper.atlas import (AtlasError, AtlasGrid, _primary, atlas_claims, map_data, run_atlas, run_cell, status_counts)
from verify.cli import atlas_main
from verify.core import REGISTRY
from verify.core.runner import code_hash

#: cheap general claims with a key figure or a parameter-dependent verdict (one skips where the barrier closes)
CLAIMS = ("lemma-8", "theorem-5")
#: two rho_v by one rho_d (not square, so a transposed map is caught); the barrier closes at (0.9, 1.0) only
GRID = AtlasGrid.regular(2, 1, (0.2, 0.9), (1.0, 1.0))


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
    assert "\\section{The claim atlas}" in tex and "atlas-theorem-5.pdf" in tex and "atlas-lemma-8.pdf" in tex
    assert "2\\,$\\times$\\,1" in tex and "certified in 2 of 2 cells" in tex   # lemma-8 holds at every cell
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
