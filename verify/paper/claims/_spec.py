"""How a claim module declares a claim: :func:`claim`, next to the claim's check, with its whole spec.

A claim's spec is id, title, the paper's location and statement, its section, dependencies, its methods with the
status each is expected to end with per run depth (``expect``), the certifying set, whether it is stated for general
parameters (the claim atlas maps it), its cost, the claim it corrects, and what it requires. The key figure and the
figures are declared beside the check too (``@key_figure``, ``ctx.save_figure``). The catalogue
(:mod:`verify.paper.claims.catalogue`) keeps only the order and the hypotheses: adding a claim touches its module
and the order.
"""
from __future__ import annotations

from verify.core import REGISTRY, Claim, Status

__all__ = ["claim", "parse_expectations", "SEC3", "SEC4", "SEC5", "SEC6", "APPA", "BEYOND", "CORRECTED"]

#: the paper's parts, as the report's sections name them
SEC3 = "3 System model"
SEC4 = "4 Motion strategies"
SEC5 = "5 The value of information"
SEC6 = "6 The image-based strategy"
APPA = "A Previous supporting results"
BEYOND = "B Beyond the paper: the game's true value"
CORRECTED = "C Corrected statements"


def parse_expectations(spec: str) -> tuple[list[tuple[str, Status]], list[tuple[str, str, Status]]]:
    """``"name=status name2=status|quick=status ..."`` as the pinned ``(name, status)`` pairs and the per-depth
    overrides ``(depth, name, status)`` (:meth:`verify.core.Registry.pin_methods`)."""
    base, at = [], []
    for token in spec.split():
        name, _, rest = token.partition("=")
        default, *overrides = rest.split("|")
        base.append((name, Status(default)))
        for o in overrides:
            depth, _, st = o.partition("=")
            at.append((depth, name, Status(st)))
    return base, at


def claim(id, title, location, statement, section, *, depends=(), methods=(), expect="", expected=Status.SKIPPED,
          expected_reason="", requires_capture=False, pending=(), issue=None, certifying=(), expected_at=(),
          pending_detail="", cost=1.0, corrects=None, general=False, sampled=()) -> Claim:
    """Declare one claim in :data:`verify.core.REGISTRY` with its whole spec (the fields of :class:`verify.core.Claim`).

    ``expect`` pins every declared method's expected status at the default parameters, ``"name=status"`` with
    ``"|quick=status"`` (or ``|thorough=``) where a depth differs (:func:`parse_expectations`): a run deviates when a
    method does. ``requires_capture`` requires the catalogue's hypothesis ``capture``; ``cost`` is rough seconds at
    the default depth on 2 cores (a scheduling hint; the atlas leaves the heavy ones out by default); ``general``
    marks a claim the paper states for general parameters (the claim atlas maps it); ``issue`` names the issue that
    will implement a claim expected ``skipped``; ``sampled`` names the methods that judge a finite sample (each
    reports its count, ``Outcome.method(..., samples=n)``, and a pass over none is undecided).
    """
    if expected is Status.SKIPPED and not expected_reason:
        expected_reason = f"not implemented (issue {issue})" if issue else "not implemented"
    c = REGISTRY.add(Claim(id=id, title=title, location=location, statement=statement, section=section,
                           depends=tuple(depends), methods=tuple(methods), expected=expected,
                           expected_reason=expected_reason, requires=("capture",) if requires_capture else (),
                           pending=tuple(pending), certifying=tuple(certifying), expected_at=tuple(expected_at),
                           pending_detail=pending_detail, cost=float(cost), corrects=corrects, general=general,
                           sampled=tuple(sampled)))
    base, at = parse_expectations(expect)
    REGISTRY.pin_methods(id, base, at)
    return c
