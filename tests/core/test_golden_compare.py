"""The golden comparison (``verify.core.compare``) finds every real difference and nothing but: it is the check of a
redesign, so it must be able to fail."""
from __future__ import annotations

import copy
import json

import pytest

from verify.core.compare import compare_results, main


def _doc():
    return {"parameters": {"l": 1.0, "b": 0.75},
            "claims": {"a": {"status": "certified", "expected": "certified", "expected_methods": {"m": "certified"},
                             "methods": [{"name": "m", "status": "certified", "detail": "proved in 0.41 s"}],
                             "evidence": {"value": 2.5, "rows": [1, 2, 3], "seconds": 0.4, "memoized": True,
                                          "negative_control": {"seconds_once": 0.1, "margin": 0.25},
                                          "cost_us": 0.7, "solves_from_cache": False,
                                          "note": "the module verify.game.simulate, file verify/game/simulate.py"},
                             "errata": [], "figures": [], "seconds": 1.2, "cached": False},
                       "b": {"status": "refuted", "expected": "refuted", "expected_methods": {}, "methods": [],
                             "evidence": {}, "errata": [{"claim": "b", "kind": "false"}], "figures": []}},
            "errata": [{"claim": "b", "kind": "false"}]}


def test_a_run_equals_itself_and_timings_and_cache_flags_are_left_out():
    a, b = _doc(), _doc()
    ev = b["claims"]["a"]["evidence"]
    ev.update(seconds=9.0, memoized=False, cost_us=3.0, solves_from_cache=True)
    ev["negative_control"]["seconds_once"] = 2.0
    b["claims"]["a"]["methods"][0]["detail"] = "proved in 12 s"
    b["claims"]["a"]["seconds"], b["claims"]["a"]["cached"] = 30.0, True
    assert compare_results(a, b) == []


@pytest.mark.parametrize("edit, where", [
    (lambda d: d["claims"]["a"].__setitem__("status", "verified"), "claims.a.status"),
    (lambda d: d["claims"]["a"]["methods"][0].__setitem__("status", "verified"), "claims.a.methods[0].status"),
    (lambda d: d["claims"]["a"]["evidence"].__setitem__("value", 2.5 + 1e-6), "claims.a.evidence.value"),
    (lambda d: d["claims"]["a"]["evidence"]["rows"].append(4), "claims.a.evidence.rows"),
    (lambda d: d["claims"]["a"]["evidence"]["negative_control"].__setitem__("margin", 0.5),
     "claims.a.evidence.negative_control.margin"),
    (lambda d: d["claims"]["a"]["evidence"].__setitem__("new", 1), "claims.a.evidence.new: only in after"),
    (lambda d: d["claims"]["b"]["errata"].clear(), "claims.b.errata"),
    (lambda d: d["claims"].pop("b"), "claims.b: only in before"),
    (lambda d: d["parameters"].__setitem__("b", 0.5), "parameters.b"),
    (lambda d: d["claims"]["a"]["evidence"].__setitem__("value", "2.5"), "claims.a.evidence.value"),
])
def test_every_kind_of_difference_is_found(edit, where):
    a, b = _doc(), _doc()
    edit(b)
    diffs = compare_results(a, b)
    assert diffs and any(d.startswith(where) for d in diffs), diffs


def test_floats_equal_to_the_tolerance_and_nan_equals_nan():
    a, b = _doc(), _doc()
    b["claims"]["a"]["evidence"]["value"] = 2.5 * (1 + 1e-10)
    a["claims"]["a"]["evidence"]["rows"][0] = b["claims"]["a"]["evidence"]["rows"][0] = float("nan")
    assert compare_results(a, b) == []
    assert compare_results(a, b, rtol=1e-12) != []


def test_ignored_claims_and_renamed_modules():
    a, b = _doc(), _doc()
    b["claims"]["a"]["evidence"]["note"] = "the module verify.paper.game.play, file verify/paper/game/play.py"
    b["claims"]["b"]["status"] = "failed"
    assert len(compare_results(a, b)) == 2
    renames = (("verify.game.simulate", "verify.paper.game.play"),)
    assert compare_results(a, b, ignore=("b",), renames=renames) == []
    assert compare_results(a, b, ignore=("b",), renames=(("verify.game", "verify.paper.game"),)) != []   # only the named


def test_the_command_line_exits_1_on_a_difference(tmp_path, capsys):
    a, b = _doc(), copy.deepcopy(_doc())
    b["claims"]["a"]["status"] = "refuted"
    (tmp_path / "a.json").write_text(json.dumps(a))
    (tmp_path / "b.json").write_text(json.dumps(b))
    (tmp_path / "r.txt").write_text("# a comment\nverify.game.simulate verify.paper.game.play\n")
    assert main([str(tmp_path / "a.json"), str(tmp_path / "a.json")]) == 0
    assert main([str(tmp_path / "a.json"), str(tmp_path / "b.json"), "--renames", str(tmp_path / "r.txt")]) == 1
    assert "claims.a.status" in capsys.readouterr().out
    assert main([str(tmp_path / "a.json"), str(tmp_path / "b.json"), "--ignore", "a"]) == 0
