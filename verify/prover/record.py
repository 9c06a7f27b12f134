"""One record shape for every rigorous certificate and witness a check runs (issue 13).

A check that runs a certificate appends :func:`certificate_record` to its evidence under
``"certificates"`` (see :func:`add_certificate`); the report's table of certificates and the
closing counts read that list from every claim, so the domain, the verdict, the boxes and
the seconds of each proof are stated once, in the same words, everywhere.

``kind`` says what was proven:

* ``"point"``: the claim at the run's parameters (exact rationals);
* ``"parameter-box"``: the claim for every parameter in a box of ``(rho_v, rho_d)`` (or of
  another stated parameter set); a failure there is a finding about those parameters, not
  about the run's;
* ``"witness"``: a counterexample, re-evaluated in ball arithmetic.

``verdict`` is ``"proven"`` (the statement holds on the whole domain; for a witness: the
counterexample is rigorous), ``"refuted"`` (a rigorous point where the statement fails:
``witness``) or ``"undecided"`` (budget exhausted, or an enclosure straddles the threshold).
"""
from __future__ import annotations

from typing import Any, Mapping

from verify.core.status import Verdict

__all__ = ["VERDICTS", "KINDS", "certificate_record", "add_certificate", "collect_controls"]

#: the certificate verdicts, from the one status vocabulary (:class:`verify.core.status.Verdict`)
VERDICTS = tuple(str(v) for v in Verdict)
KINDS = ("point", "parameter-box", "witness")


def collect_controls(proof: Any) -> dict:
    """The negative controls found in a proof's evidence (issue 15): every ``negative_control`` entry (the prover's
    :func:`~verify.prover.arb.prove_positive`, the SOS validation) and ``negative_controls`` entry (the identity
    prover's), nested anywhere in ``proof``; with the smallest certified margin (``min_lower_bound`` or
    ``min_G_lower_bound`` of an accepted branch-and-bound, ``margin`` of an SOS control).

    Returns ``{"count", "passed", "kinds", "margin"}``: ``count`` controls, ``passed`` whether all of them passed
    (none certified), ``margin`` ``None`` when the proof has no branch-and-bound or SOS part.
    """
    found, margins, kinds = [], [], set()

    def walk(o: Any) -> None:
        if isinstance(o, Mapping):
            nc = o.get("negative_control")
            if isinstance(nc, Mapping):
                found.append(bool(nc.get("passed")))
                kinds.add("sos" if "touching" in nc and isinstance(nc.get("touching"), str) else "branch-and-bound")
                for key in ("margin",):
                    try:
                        margins.append(float(nc[key]))
                    except (KeyError, TypeError, ValueError):
                        pass
            ncs = o.get("negative_controls")
            if isinstance(ncs, Mapping):
                for name, v in ncs.items():
                    if isinstance(v, Mapping) and "passed" in v:
                        found.append(bool(v["passed"]))
                        kinds.add(str(name))
            if o.get("verdict") in (True, "proven"):
                for key in ("min_lower_bound", "min_G_lower_bound"):
                    v = o.get(key)
                    if isinstance(v, (int, float)) and not isinstance(v, bool):
                        margins.append(float(v))
            for v in o.values():
                walk(v)
        elif isinstance(o, (list, tuple)):
            for v in o:
                walk(v)
    walk(proof)
    return {"count": len(found), "passed": all(found), "kinds": sorted(kinds),
            "margin": min(margins) if margins else None}


def certificate_record(method: str, kind: str, statement: str, domain: Mapping[str, Any], verdict: str, *,
                       boxes: int = 0, seconds: float = 0.0, witness: Mapping[str, Any] | None = None,
                       proof: Any = None, **extra: Any) -> dict:
    """The JSON record of one certificate or witness.

    Parameters
    ----------
    method : str
        The claim's method that reports it (a name the catalogue declares).
    kind : {"point", "parameter-box", "witness"}
        What the certificate is about (module docstring).
    statement : str
        What is proven, in words, with its domain.
    domain : mapping
        ``name -> [lo, hi]`` (strings of exact rationals or decimal bounds) or ``name -> value``.
    verdict : {"proven", "refuted", "undecided"}
        The outcome.
    boxes : int
        Boxes examined by the branch-and-bound (0 for a closed-form enclosure).
    seconds : float
        Wall time.
    witness : mapping, optional
        The rigorous point where the statement fails (``refuted``), or the counterexample (``witness`` kind).
    proof : object, optional
        The proof's own evidence (the prover's certificates, nested anywhere): its negative controls and margin are
        recorded (:func:`collect_controls`). A ``proven`` point or parameter-box certificate must carry at least one
        control, all passed (``ValueError`` otherwise: a certificate without its control is not accepted).
    **extra
        Anything else worth keeping (enclosures, margins).

    Returns
    -------
    dict
        ``{"method", "kind", "statement", "domain", "verdict", "boxes", "seconds", "witness", "negative_control",
        ...}``.
    """
    if kind not in KINDS:
        raise ValueError(f"certificate kind must be one of {KINDS}, not {kind!r}")
    if verdict not in VERDICTS:
        raise ValueError(f"certificate verdict must be one of {VERDICTS}, not {verdict!r}")
    controls = collect_controls(proof)
    if verdict == "proven" and kind != "witness" and not (controls["count"] and controls["passed"]):
        raise ValueError(f"certificate {statement[:80]!r} of {method!r}: a proven {kind} certificate must carry its "
                         f"negative control (found {controls['count']}, passed: {controls['passed']})")
    dom = {str(k): ([str(x) for x in v] if isinstance(v, (list, tuple)) else str(v)) for k, v in domain.items()}
    return {"method": method, "kind": kind, "statement": statement, "domain": dom, "verdict": verdict,
            "boxes": int(boxes), "seconds": round(float(seconds), 4),
            "witness": None if witness is None else {str(k): str(v) for k, v in witness.items()},
            "negative_control": controls, **extra}


def add_certificate(evidence: dict, record: Mapping[str, Any]) -> dict:
    """Append ``record`` to ``evidence["certificates"]`` and return it."""
    evidence.setdefault("certificates", []).append(dict(record))
    return dict(record)
