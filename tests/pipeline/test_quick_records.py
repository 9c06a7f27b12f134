"""Single claims at the paper's parameters, read from the session's one quick run (``conftest.quick_records``)
instead of running their checks again."""
import json

from verify.core import RunRecord
from verify.core.runner import run_one
from verify.paper.params import GameParameters


def test_run_record_round_trip_of_a_real_record(quick_records):
    rec = {k: v for k, v in quick_records["lemma-6"].items() if k in RunRecord.FIELDS}
    assert rec["status"] == "certified" and rec["errata"]
    assert RunRecord.from_dict(rec).to_dict() == rec
    assert RunRecord.from_dict(json.loads(json.dumps(rec))).to_dict() == rec


def test_eq_9_characteristics_are_verified_where_the_ts_is_not_empty(quick_records):
    """The other side of tests/core/test_soundness.py's empty-TS case: at the paper's parameters the characteristics
    switch on the TS and agree with Eq. (9)."""
    methods = {m["name"]: m["status"] for m in quick_records["eq-9"]["methods"]}
    assert methods["characteristics"] == "verified"


def test_theorem_4_in_other_units_gives_the_same_verdicts(quick_records, tmp_path):
    """Theorem 4 at the paper's game in units five (lengths) and ten (speeds) times larger: the same ratios, so the
    same claim and method statuses as the session's quick run (the pairs were once scaled twice, a ParameterError)."""
    p = GameParameters(l=5.0, b=3.75, Vp_max=10.0, Ve_max=6.0, Ve=3.0, q1=(4.1815, 3.1305))
    rec = run_one("theorem-4", p, True, str(tmp_path))
    assert rec["status"] != "error", rec.get("error")
    paper = quick_records["theorem-4"]
    assert rec["status"] == paper["status"]
    assert {m["name"]: m["status"] for m in rec["methods"]} == {m["name"]: m["status"] for m in paper["methods"]}
    rows = rec["evidence"]["capture_by_simulation"]["rows"]
    assert abs(rows[0]["rho_v"] - p.rho_v) < 1e-12 and abs(rows[0]["rho_d"] - p.rho_d) < 1e-12
