"""The typed results.json document (verify/core/results.py) and the typed evidence records (verify/core/evidence.py):
round trips, and malformed documents refused with a RecordError naming the field."""
from __future__ import annotations

import copy
import json

import jsonschema
import pytest

from verify.core import RecordError
from verify.core.evidence import CertificateRecord, KeyFigureValue, NegativeControls, PowerFigure
from verify.core.results import SCHEMA_FILE, ClaimResult, Results, json_schema, load_results

CONTROLS = {"count": 1, "passed": True, "kinds": ["branch-and-bound"], "margin": 0.25}
CERT = {"method": "arb", "kind": "point", "statement": "f > 0", "domain": {"x": ["0", "1"], "y": "1/2"},
        "verdict": "proven", "boxes": 3, "seconds": 0.01, "witness": None, "negative_control": CONTROLS,
        "reason": "kept", "enclosure": [1, 2]}
POWER = {"TS scaled": 1e-4, "BS moved": None, "grid_points": 40, "samples": 400, "meaning": "m",
         "offsets": [0.1, 0.2], "ladder": {"lo": 1e-6, "hi": 0.1, "per_decade": 2, "refine": 4}}


def _claim(**extra):
    rec = {"status": "certified", "expected": "certified", "expected_methods": {"arb": "certified"}, "title": "T",
           "location": "Lemma 1", "statement": "S.", "section": "3 Model", "depends": [], "planned_methods": ["arb"],
           "pending": [], "expected_reason": "", "methods": [{"name": "arb", "status": "certified", "detail": "d"}],
           "evidence": {"n": 1, "certificates": [copy.deepcopy(CERT)], "power": {"dense": copy.deepcopy(POWER)}},
           "errata": [{"claim": "a", "kind": "typo", "printed": "p", "derived": "d", "detail": "w"}],
           "figures": [], "derivation": [], "seconds": 0.5, "cached": False}
    rec.update(extra)
    return rec


def _doc():
    b = _claim(evidence={}, errata=[])
    b = {**{k: b[k] for k in list(b)[:11]}, "expected_at": {"thorough": "refuted"}, "corrects": "a",
         **{k: b[k] for k in list(b)[11:]}}   # the order of the JSON form: the metadata, then the run record
    claims = {"a": _claim(), "b": b}
    return {"schema": 1, "paper": "P", "parameters": {"l": 1.0},
            "run": {"quick": True, "thorough": False, "jobs": 2, "only": None, "started": "s", "finished": "f",
                    "rule_violations": []}, "claims": claims,
            "errata": list(claims["a"]["errata"]),
            "findings": [{"id": "f", "cause": "c.", "severity": "typo", "severity_text": "typo",
                          "provenance": "this paper", "citation": "", "location": "", "claims": ["a"], "errata": [],
                          "change": "x.", "evidence": "sampled", "proof": [], "active": False, "claims_refuted": [],
                          "errata_shown": [], "evidence_shown": None, "statuses": {"a": "certified"}}],
            "environment": {"python": "3"},
            "timing": {"total_seconds": 1.0, "claim_seconds": 0.5, "cache_hits": 0, "claims_run": 2}}


def test_the_document_round_trips_exactly(tmp_path):
    doc = _doc()
    res = Results.from_dict(doc)
    assert json.dumps(res.to_dict()) == json.dumps(doc)   # same keys, same values, same order
    a = res.claims["a"]
    assert a.certificates[0].negative_control.margin == 0.25 and a.certificates[0].extra["reason"] == "kept"
    assert a.power[0].displacements == {"TS scaled": 1e-4, "BS moved": None, "grid_points": 40}
    assert a.power[0].ladder["hi"] == 0.1 and not a.deviates()
    assert res.claims["b"].corrects == "a" and res.errata[0].claim == "a"
    path = tmp_path / "results.json"
    path.write_text(json.dumps(doc))
    assert load_results(path) == res


@pytest.mark.parametrize("edit, field", [
    (lambda d: d["claims"]["a"].pop("title"), "missing title"),
    (lambda d: d["claims"]["a"].update(status="mystery"), "unknown status 'mystery'"),
    (lambda d: d["claims"]["a"]["methods"][0].update(status="great"), "unknown status 'great'"),
    (lambda d: d["claims"]["a"]["evidence"]["certificates"][0].update(verdict="maybe"), "verdict"),
    (lambda d: d["claims"]["a"]["evidence"]["certificates"][0].pop("domain"), "missing domain"),
    (lambda d: d["claims"]["a"]["evidence"]["certificates"][0].update(boxes=-1), "boxes"),
    (lambda d: d["claims"]["a"]["evidence"]["certificates"][0]["negative_control"].pop("passed"), "missing passed"),
    (lambda d: d["claims"]["a"]["evidence"].update(certificates={"x": CERT}), "certificates must be a list"),
    (lambda d: d["claims"]["a"]["evidence"]["power"]["dense"].pop("ladder"), "missing ladder"),
    (lambda d: d["claims"]["a"].update(surprise=1), "unknown field(s) surprise"),
    (lambda d: d["run"].pop("started"), "run: missing started"),
    (lambda d: d.pop("timing"), "missing timing"),
    (lambda d: d.update(schema=2), "schema 2"),
    (lambda d: d["claims"]["a"].update(skip_reason="why"), "skip_reason"),
])
def test_malformed_documents_are_refused_naming_the_field(edit, field):
    doc = _doc()
    edit(doc)
    with pytest.raises(RecordError, match=None) as info:
        Results.from_dict(doc)
    assert field in str(info.value)


def test_a_partial_read_fills_in_defaults_and_keeps_unknown_words():
    doc = {"schema": 1, "claims": {"x": {"status": "mystery", "expected": "certified", "depends": []}}}
    res = Results.from_dict(doc, partial=True)
    assert res.claims["x"].status == "mystery" and res.claims["x"].title == "" and res.errata == ()
    with pytest.raises(RecordError, match="results: missing paper, parameters, run"):
        Results.from_dict(doc)
    with pytest.raises(RecordError, match="claim 'x': missing expected_methods, title"):
        ClaimResult.from_dict("x", doc["claims"]["x"])
    bad = copy.deepcopy(doc)
    bad["claims"]["x"]["evidence"] = {"certificates": [{**CERT, "kind": "vague"}]}
    with pytest.raises(RecordError, match="kind"):   # the reserved parts are typed in a partial read too
        Results.from_dict(bad, partial=True)


def test_load_results_names_the_file(tmp_path):
    path = tmp_path / "r.json"
    path.write_text("{not json")
    with pytest.raises(RecordError, match="not JSON"):
        load_results(path)
    path.write_text(json.dumps({**_doc(), "claims": {"a": _claim(expected="sure")}}))
    with pytest.raises(RecordError, match=r"r\.json: claim 'a': .*expected: unknown status 'sure'"):
        load_results(path)


def test_evidence_records_round_trip_and_validate():
    c = CertificateRecord.from_dict(CERT)
    assert c.to_dict() == CERT and list(c.to_dict()) == list(CERT) and c.domain_text == "x in [0, 1]; y = 1/2"
    with pytest.raises(RecordError, match="must carry its negative control"):
        CertificateRecord.from_dict({**CERT, "negative_control": {**CONTROLS, "count": 0}})
    with pytest.raises(RecordError, match="extra repeats"):
        CertificateRecord("m", "point", "s", {}, "undecided", extra={"kind": "x"})
    p = PowerFigure.from_dict("dense", POWER)
    assert p.to_dict() == POWER and list(p.to_dict()) == list(POWER)
    assert list(PowerFigure("m", {"a": 1.0}, {"hi": 0.1}, samples=3).to_dict()) == ["a", "samples", "ladder"]
    assert NegativeControls.from_dict(CONTROLS).to_dict() == CONTROLS
    with pytest.raises(RecordError, match="unknown field"):
        NegativeControls.from_dict({**CONTROLS, "extra": 1})
    assert NegativeControls.collect({"a": [{"negative_control": {"passed": True, "margin": 0.5}},
                                           {"verdict": True, "min_lower_bound": 0.1}]}).margin == 0.1
    k = KeyFigureValue.from_dict({"name": "phi*", "unit": "deg", "value": 12.5})
    assert k.to_dict() == {"name": "phi*", "unit": "deg", "value": 12.5}
    with pytest.raises(RecordError, match="finite"):
        KeyFigureValue("phi*", "deg", float("nan"))
    with pytest.raises(RecordError, match="missing value"):
        KeyFigureValue.from_dict({"name": "phi*", "unit": "deg"})


def test_a_claim_record_breaking_the_run_record_rules_is_refused():
    with pytest.raises(RecordError, match="claim 'a': record: an error is given exactly"):
        ClaimResult.from_dict("a", _claim(status="error"))


def test_the_schema_file_is_current():
    assert json.loads(SCHEMA_FILE.read_text(encoding="utf-8")) == json_schema()
    jsonschema.validate(_doc(), json_schema())
    bad = _doc()
    bad["schema"] = "one"
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, json_schema())
