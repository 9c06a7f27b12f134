"""One record shape for every rigorous certificate and witness a check runs (issue 13).

The type is :class:`~verify.core.evidence.CertificateRecord` (in the core, since ``results.json``'s loader validates
it); this module is its producer.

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

from typing import Any, Mapping, Sequence

from verify.core.evidence import KINDS, VERDICTS, CertificateRecord, NegativeControls

__all__ = ["VERDICTS", "KINDS", "CertificateRecord", "NegativeControls", "certificate_record", "add_certificate",
           "collect_controls", "controls_of"]


def controls_of(proof: Any) -> NegativeControls:
    """The negative controls found in a proof's evidence, typed (:meth:`NegativeControls.collect`): every
    ``negative_control`` entry (the prover's :func:`~verify.prover.arb.prove_positive`, the SOS validation) and
    ``negative_controls`` entry (the identity prover's), nested anywhere in ``proof``, with the smallest certified
    margin (``min_lower_bound`` or ``min_G_lower_bound`` of an accepted branch-and-bound, ``margin`` of a control)."""
    return NegativeControls.collect(proof)


def collect_controls(proof: Any) -> dict:
    """The JSON form of :func:`controls_of` (issue 15).

    Returns ``{"count", "passed", "kinds", "margin"}``: ``count`` controls, ``passed`` whether all of them passed
    (none certified), ``margin`` ``None`` when the proof has no branch-and-bound or SOS part.
    """
    return controls_of(proof).to_dict()


def certificate_record(method: str, kind: str, statement: str, domain: Mapping[str, Any], verdict: str, *,
                       boxes: int = 0, seconds: float = 0.0, witness: Mapping[str, Any] | None = None,
                       proof: Any = None, needs: Mapping[str, Any] | None = None,
                       covers: Sequence[Mapping[str, Any]] | Mapping[str, Sequence[Mapping[str, Any]]] | None = None,
                       **extra: Any) -> dict:
    """The JSON record of one certificate or witness, built and validated as a :class:`CertificateRecord`.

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
        recorded (:func:`controls_of`). A ``proven`` point or parameter-box certificate must carry at least one
        control, all passed (:class:`~verify.core.records.RecordError`, a ``ValueError``, otherwise: a certificate
        without its control is not accepted).
    needs : mapping, optional
        The domain the statement needs, ``name -> [lo, hi]`` (exact rationals, or Arb balls ``"[m +/- r]"`` for
        irrational ends), computed from the parameters and the statement independently of the certificate's own
        set-up. A ``proven`` record whose proven domain does not contain it deviates
        (:data:`verify.core.rules.DOMAIN_RULE`).
    covers : sequence of mapping, or mapping, optional
        The boxes the branch-and-bound actually proved (each ``name -> [lo, hi]``, ``"any"`` for a variable the
        inequality does not involve; a union where the proof is piecewise, so a gap between boxes shows), or
        ``part -> boxes`` when the certificate is several inequalities (each must cover ``needs``); without it the
        proven domain is ``domain``.
    **extra
        Anything else worth keeping (enclosures, margins).

    Returns
    -------
    dict
        :meth:`CertificateRecord.to_dict`: ``{"method", "kind", "statement", "domain", "verdict", "boxes",
        "seconds", "witness", "negative_control", ...}``.
    """
    def strs(box):
        return {str(k): ([str(x) for x in v] if isinstance(v, (list, tuple)) else str(v)) for k, v in box.items()}
    return CertificateRecord(method, kind, statement, strs(domain), verdict, boxes=int(boxes),
                             seconds=round(float(seconds), 4),
                             witness=None if witness is None else {str(k): str(v) for k, v in witness.items()},
                             negative_control=controls_of(proof), extra=extra,
                             needs=None if needs is None else strs(needs),
                             covers=None if covers is None else (
                                 {str(k): [strs(bx) for bx in v] for k, v in covers.items()}
                                 if isinstance(covers, Mapping) else tuple(strs(bx) for bx in covers))).to_dict()


def add_certificate(evidence: dict, record: Mapping[str, Any]) -> dict:
    """Append ``record`` (validated: :meth:`CertificateRecord.from_dict`) to ``evidence["certificates"]`` and return
    it."""
    CertificateRecord.from_dict(record)
    evidence.setdefault("certificates", []).append(dict(record))
    return dict(record)
