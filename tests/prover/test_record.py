"""The certificate record's producer (verify/prover/record.py) builds and validates the typed record."""
from __future__ import annotations

import pytest

from verify.core import RecordError
from verify.core.evidence import CertificateRecord
from verify.prover.record import add_certificate, certificate_record, collect_controls, controls_of

PROOF = {"steps": [{"verdict": True, "min_lower_bound": 0.5, "negative_control": {"passed": True, "margin": 0.25}}]}


def test_certificate_record_returns_the_typed_records_json_form():
    rec = certificate_record("arb", "parameter-box", "f > 0 on the box", {"rho_v": (0.1, 0.2)}, "proven", boxes=7,
                             seconds=0.123456, proof=PROOF, reason="kept")
    assert list(rec) == ["method", "kind", "statement", "domain", "verdict", "boxes", "seconds", "witness",
                         "negative_control", "reason"]
    assert rec["domain"] == {"rho_v": ["0.1", "0.2"]} and rec["seconds"] == 0.1235
    assert rec["negative_control"] == {"count": 1, "passed": True, "kinds": ["branch-and-bound"], "margin": 0.25}
    assert CertificateRecord.from_dict(rec).to_dict() == rec
    assert controls_of(PROOF).to_dict() == collect_controls(PROOF)


@pytest.mark.parametrize("args, field", [
    (("arb", "box", "s", {}, "proven"), "kind"),
    (("arb", "point", "s", {}, "probably"), "verdict"),
    (("", "point", "s", {}, "undecided"), "method"),
    (("arb", "point", "s", {}, "proven"), "must carry its negative control"),
])
def test_a_malformed_certificate_is_refused_naming_the_field(args, field):
    with pytest.raises(RecordError) as info:
        certificate_record(*args)
    assert field in str(info.value)


def test_add_certificate_validates_what_it_appends():
    evidence: dict = {}
    add_certificate(evidence, certificate_record("m", "witness", "fails", {"x": 1}, "refuted", witness={"x": 0.5}))
    assert evidence["certificates"][0]["witness"] == {"x": "0.5"}
    bad = dict(evidence["certificates"][0])
    del bad["boxes"]
    with pytest.raises(RecordError, match="missing boxes"):
        add_certificate(evidence, bad)
    assert len(evidence["certificates"]) == 1
