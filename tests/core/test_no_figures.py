"""A run without figures (``figure_dir=None``): the same verdict, a record without figure entries, and a cache entry of
its own, so that a run that wants the figures never gets a record without them."""
from verify.core.runner import RunConfig, _cache_key, run_cached, run_one
from verify.core import REGISTRY
from verify.paper.params import DEFAULTS

CLAIM = "theorem-1"   # cheap, draws Fig. 5


def test_the_verdict_does_not_depend_on_the_figures(quick_records):
    rec = run_one(CLAIM, DEFAULTS, True, None)
    drawn = quick_records[CLAIM]   # the session's quick run, with its figures
    assert drawn["figures"] and rec["figures"] == []
    assert rec["status"] == drawn["status"]
    assert [(m["name"], m["status"]) for m in rec["methods"]] == [(m["name"], m["status"]) for m in drawn["methods"]]


def test_a_record_without_figures_is_not_served_to_a_run_that_draws(tmp_path):
    bare = RunConfig(params=DEFAULTS, quick=True, cache_dir=tmp_path / "cache", figure_dir=None, progress=False)
    drawn = RunConfig(params=DEFAULTS, quick=True, cache_dir=tmp_path / "cache", figure_dir=tmp_path / "figs",
                      progress=False)
    assert _cache_key(REGISTRY[CLAIM], bare) != _cache_key(REGISTRY[CLAIM], drawn)
    first = run_cached(CLAIM, bare)
    assert first["figures"] == [] and not first["cached"]
    assert run_cached(CLAIM, bare)["cached"]                  # its own entry serves it again
    second = run_cached(CLAIM, drawn)
    assert not second["cached"] and second["figures"]
    assert all((tmp_path / "figs" / f["file"]).is_file() for f in second["figures"])
