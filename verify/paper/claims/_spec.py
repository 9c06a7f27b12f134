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

__all__ = ["claim", "parse_expectations", "parse_sample_floors", "parse_power_floors", "parse_bound_pins",
           "coverage_word", "SEC3", "SEC4", "SEC5", "SEC6", "APPA", "BEYOND", "CORRECTED"]

#: the paper's parts, as the report's sections name them
SEC3 = "3 System model"
SEC4 = "4 Motion strategies"
SEC5 = "5 The value of information"
SEC6 = "6 The image-based strategy"
APPA = "A Previous supporting results"
BEYOND = "B Beyond the paper: the game's true value"
CORRECTED = "C Corrected statements"


def _parse_pins(spec: str, value):
    """``"name=v name2=v|quick=w ..."`` as ``(name, value(v))`` pairs at the default depth and ``(depth, name,
    value(w))`` overrides: the one format of :func:`parse_expectations` and :func:`parse_sample_floors`."""
    base, at = [], []
    for token in spec.split():
        name, _, rest = token.partition("=")
        default, *overrides = rest.split("|")
        base.append((name, value(default)))
        for o in overrides:
            depth, _, v = o.partition("=")
            at.append((depth, name, value(v)))
    return base, at


def parse_expectations(spec: str) -> tuple[list[tuple[str, Status]], list[tuple[str, str, Status]]]:
    """``"name=status name2=status|quick=status ..."`` as the pinned ``(name, status)`` pairs and the per-depth
    overrides ``(depth, name, status)`` (:meth:`verify.core.Registry.pin_methods`)."""
    return _parse_pins(spec, Status)


def parse_sample_floors(spec: str) -> tuple[list[tuple[str, int]], list[tuple[str, str, int]]]:
    """``"name=120|quick=40 name2=9"`` as the pinned sample floors ``(name, n)`` at the default depth and the per-depth
    overrides ``(depth, name, n)`` (:meth:`verify.core.Registry.pin_strength`)."""
    return _parse_pins(spec, int)


def _eps(word: str | float | None) -> float | None:
    return None if word is None or str(word).strip().lower() == "none" else float(word)


def parse_power_floors(spec) -> tuple[list[tuple[str, str, float | None]], list[tuple[str, str, str, float | None]]]:
    """``{method: {object: "2.4e-04|quick=4.1e-04"}}`` (a number: the same at every depth; ``"none"``: not pinned,
    nothing on the ladder detected) as the pinned power floors ``(method, object, eps)`` at the default depth and the
    per-depth overrides ``(depth, method, object, eps)`` (:meth:`verify.core.Registry.pin_strength`)."""
    base, at = [], []
    for method, objects in (spec or {}).items():
        for obj, value in objects.items():
            default, *overrides = str(value).split("|") if isinstance(value, str) else [value]
            base.append((method, obj, _eps(default)))
            for o in overrides:
                depth, _, eps = o.partition("=")
                at.append((depth, method, obj, _eps(eps)))
    return base, at


def _number(word: str):
    word = word.strip()
    try:
        return int(word)
    except ValueError:
        return float(word)


def _figure(word: str):
    """One pinned figure: ``"a:b"`` a span, ``"a,b,c"`` (or ``"a,"``) a set, else a number."""
    word = str(word).strip()
    if ":" in word:
        lo, _, hi = word.partition(":")
        return {"min": float(lo), "max": float(hi)}
    if "," in word:
        return [_number(w) for w in word.split(",") if w.strip()]
    return _number(word)


def coverage_word(value) -> str:
    """A measured tolerance or coverage figure as :func:`parse_bound_pins` reads it back (10 significant digits)."""
    if isinstance(value, dict):
        return f"{value['min']:.10g}:{value['max']:.10g}"
    if isinstance(value, (list, tuple)):
        return ",".join(f"{v:.10g}" if isinstance(v, float) else str(v) for v in value) + ("," if len(value) == 1 else "")
    return str(value) if isinstance(value, int) else f"{value:.10g}"


def parse_bound_pins(spec) -> tuple[list[tuple[str, str, object]], list[tuple[str, str, str, object]]]:
    """``{method: {name: "1e-08|quick=2e-08"}}`` as the pinned tolerances or coverage figures ``(method, name, value)``
    at the default depth and the per-depth overrides ``(depth, method, name, value)``
    (:meth:`verify.core.Registry.pin_bounds`). A figure is a number, a span ``"a:b"`` (``{"min": a, "max": b}``) or
    a set ``"a,b"`` (a list; one member: ``"a,"``); an empty default (``"|quick=v"``) pins that depth only."""
    base, at = [], []
    for method, names in (spec or {}).items():
        for name, value in names.items():
            default, *overrides = str(value).split("|") if isinstance(value, str) else [value]
            if not (isinstance(default, str) and not default.strip()):   # "|quick=v": pinned at that depth only
                base.append((method, name, _figure(default) if isinstance(default, str) else default))
            for o in overrides:
                depth, _, v = o.partition("=")
                at.append((depth, method, name, _figure(v)))
    return base, at


def claim(id, title, location, statement, section, *, depends=(), methods=(), expect="", expected=Status.SKIPPED,
          expected_reason="", requires_capture=False, pending=(), issue=None, certifying=(), expected_at=(),
          pending_detail="", cost=1.0, corrects=None, general=False, sampled=(), samples="", scope=None,
          power=None, tolerance=None, coverage=None) -> Claim:
    """Declare one claim in :data:`verify.core.REGISTRY` with its whole spec (the fields of :class:`verify.core.Claim`).

    ``expect`` pins every declared method's expected status at the default parameters, ``"name=status"`` with
    ``"|quick=status"`` (or ``|thorough=``) where a depth differs (:func:`parse_expectations`): a run deviates when a
    method does. ``requires_capture`` requires the catalogue's hypothesis ``capture``; ``cost`` is rough seconds at
    the default depth on 2 cores (a scheduling hint; the atlas leaves the heavy ones out by default); ``general``
    marks a claim the paper states for general parameters (the claim atlas maps it); ``issue`` names the issue that
    will implement a claim expected ``skipped``; ``sampled`` names the methods that judge a finite sample (each
    reports its count, ``Outcome.method(..., samples=n)``, and a pass over none is undecided). ``samples`` pins each
    sampled method's sample floor per depth (``"name=120|quick=40"``, :func:`parse_sample_floors`) and ``power`` the
    largest admissible smallest detected displacement of each object its power figure tests
    (:func:`parse_power_floors`): a weaker check deviates, whatever its status (:data:`verify.core.STRENGTH_RULE`). Both
    are the observed values of the seeded runs, printed by ``tests/golden/strength.py``, not typed by hand.
    ``scope`` maps a finding (:mod:`verify.paper.claims.findings`) whose contradicted premise the check would rely on
    to the sentence saying how it keeps clear of it (the finding lists the claim in ``premise_of``).
    ``tolerance`` and ``coverage`` pin, per sampled method, the largest tolerance it may judge with and the least its
    sample must span (``{method: {name: "value|quick=value"}}``, :func:`parse_bound_pins`), measured in the same runs.
    """
    if expected is Status.SKIPPED and not expected_reason:
        expected_reason = f"not implemented (issue {issue})" if issue else "not implemented"
    c = REGISTRY.add(Claim(id=id, title=title, location=location, statement=statement, section=section,
                           depends=tuple(depends), methods=tuple(methods), expected=expected,
                           expected_reason=expected_reason, requires=("capture",) if requires_capture else (),
                           pending=tuple(pending), certifying=tuple(certifying), expected_at=tuple(expected_at),
                           pending_detail=pending_detail, cost=float(cost), corrects=corrects, general=general,
                           scope=tuple((scope or {}).items()),
                           sampled=tuple(sampled)))
    base, at = parse_expectations(expect)
    REGISTRY.pin_methods(id, base, at)
    (floors, floors_at), (pw, pw_at) = parse_sample_floors(samples), parse_power_floors(power)
    REGISTRY.pin_strength(id, floors, floors_at, pw, pw_at)
    (tol, tol_at), (cov, cov_at) = parse_bound_pins(tolerance), parse_bound_pins(coverage)
    REGISTRY.pin_bounds(id, tol, tol_at, cov, cov_at)
    return c
