"""The TS-segment certificate of Lemma 10 (:func:`~verify.paper.certify.lemma10.ts_segment_certificate`) as a claim
method: its certificate record, status and detail, shared by ``lemma-4``, ``observation-6-2``, ``lemma-10-corrected``
and ``theorem-5-corrected``."""
from __future__ import annotations

from verify.core import Outcome, Status
from verify.core.domains import ANY
from verify.paper.certify.lemma10 import ts_segment_certificate
from verify.paper.certify.needs import boxes_of, rho_of, ts_arc
from verify.prover.record import add_certificate, certificate_record

__all__ = ["ts_certificate_method"]


#: the sub-proofs whose boxes carry ``K > 0`` (B by dK/ds > 0 with the exact corner identity)
K_BOXES = ("A1: K > 0 on [s_lo, s_hi] x [0, 1/2]", "A2: K > 0 on [s_lo + delta, s_hi] x [1/2, 1]",
           "B: dK/ds > 0 on [s_lo, s_lo + delta] x [1/2, 1]")
#: the sub-proof that the TS stays in the open upper half plane on the arc
Y_BOX = "y(s) > 0 on [s_lo, s_hi] (the TS stays in the open upper half plane)"


def _domains(cert: dict, params) -> dict:
    """``needs`` (``s`` in ``[s_c, S]`` from the parameters, ``t`` in ``[0, 1]``) and ``covers`` (the proven boxes of
    ``K > 0`` and of ``y(s) > 0``; a missing one covers nothing) of the TS-segment certificate's record; none unless
    proven."""
    if not cert.get("proven"):
        return {}
    rv, rd = rho_of(params.exact())
    proofs = cert.get("proofs") or {}
    # two inequalities, each needed on the whole arc: K > 0 (three boxes) and y(s) > 0 (it does not involve t)
    return {"needs": {"s": ts_arc(rv, rd), "t": ["0", "1"]},
            "covers": {"K > 0": boxes_of(proofs, K_BOXES),
                       "y(s) > 0": [{**bx, "t": ANY} for bx in boxes_of(proofs, [Y_BOX])]}}


def ts_certificate_method(out: Outcome, params, method: str | None = None) -> tuple[dict, Status, str]:
    """Run :func:`verify.paper.certify.lemma10.ts_segment_certificate` at ``params``; return it with the status and
    detail of the method that records it (the caller names the method, so that method names stay literal).

    The certificate (Lemma 10 on ``(0, phi_TS)``: ``F(t X(s)) < 0`` below every TS point ``X(s)`` of Eq. (9)) decides
    Lemma 4, Observation 6.2 (2a, 2c) and the corrected Lemma 10 and Theorem 5. It is memoized per exact parameters
    within the process. With ``method`` its certificate record (kind ``point``) is added to the evidence under that
    method's name.

    Parameters
    ----------
    out : Outcome
        The claim's outcome: the certificate goes into ``evidence["ts_segment_certificate"]``.
    params : GameParameters
        The parameters the certificate is proven at (read as exact rationals).
    method : str, optional
        The method whose certificate record is added.

    Returns
    -------
    tuple of (dict, Status, str)
        The certificate, ``certified`` (proven) or ``failed``, and the method's detail.
    """
    cert = ts_segment_certificate(params)
    out.evidence["ts_segment_certificate"] = cert
    pe = cert.get("params_exact", {})
    if method is not None:
        add_certificate(out.evidence, certificate_record(
            method, "point", cert.get("statement") or "not proven",
            {"s": f"[s_c, S] = [{cert.get('s_c')}, {cert.get('S')}] (proof on [{cert.get('s_lo')}, {cert.get('s_hi')}])",
             "t": ["0", "1"], **{k: v for k, v in pe.items()}},
            "proven" if cert["proven"] else ("refuted" if cert.get("refuted") else "undecided"),
            boxes=cert.get("boxes", 0), seconds=cert.get("seconds", 0.0), witness=cert.get("witness"),
            reason=cert.get("reason", ""), proof=cert, **_domains(cert, params),
            **({"memoized": cert["memoized"]} if "memoized" in cert else {})))
    if cert["proven"]:
        verdict = (Status.CERTIFIED,
                   f"Arb branch-and-bound, parameters exactly (l, b, rho_v) = ({pe.get('l')}, {pe.get('b')}, {pe.get('rho_v')}): "
                   f"with X(s) the TS of Eq. (9), F(t X(s)) = (t - 1) K(s, t) exactly (F(X(s)) = 0 identically, proven by "
                   f"half-angle substitution; Cartesian F identical to the printed (A.2)), K > 0 proven on s in "
                   f"[{cert['s_lo']}, {cert['s_hi']}] (contains [s_c, S] = [{cert['s_c']}, {cert['S']}]), t in [0, 1], except "
                   f"the corner (s_c, 1), where K(s_c, t) = b^2 l^2 (1 - t) exactly and dK/ds > 0 on [s_lo, s_lo + {cert['delta']}] "
                   f"x [1/2, 1]; y(s) > 0 on the arc ({cert['boxes']} boxes, {cert['seconds']:.2f} s). So for every phi in "
                   "[0, phi_TS] the ray meets the TS once, at r_TS(phi), and F_phi < 0 on [0, r_TS(phi)): F > 0 implies "
                   "r > r_TS(phi), and min R_phi = r_TS(phi)")
    elif cert.get("witness"):
        # K <= 0 at a rigorous point: F >= 0 on a segment below the TS (or a tangency at the TS when t = 1)
        verdict = (Status.FAILED, f"the certificate does not close: {cert['reason']}; the sampled method decides")
    else:
        verdict = (Status.FAILED, f"not proven: {cert['reason']}")
    return (cert, *verdict)
