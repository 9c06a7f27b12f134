"""The rules that judge a run: the status rule, the erratum rule and the deviation rule, with their self-test.

Paper-neutral (``verify.core``). :func:`summarize` applies :data:`STATUS_RULE` to a claim's methods;
:func:`erratum_rule_problems` and :func:`rule_violations` apply :data:`ERRATUM_RULE`; :func:`deviates` and
:func:`method_deviations` compare a record with its expectations; :func:`rule_self_test` runs all of them on
known cases before a run.
"""
from __future__ import annotations

from dataclasses import replace
from typing import Any, Iterable, Mapping

from verify.core.domains import domain_problems
from verify.core.records import Erratum, MethodResult
from verify.core.status import Status

__all__ = ["STATUS_RULE", "ERRATUM_RULE", "EMPTY_SAMPLE_RULE", "REFUTING_KINDS", "summarize", "erratum_rule_problems",
           "rule_violations", "empty_sample_problem", "apply_empty_sample_rule", "method_deviations", "deviates",
           "STRENGTH_RULE", "strength_deviations", "power_slack", "bound_deviations", "DOMAIN_RULE",
           "domain_deviations",
           "RuleSelfTestError", "rule_self_test"]


_SEVERITY = [Status.REFUTED, Status.ERROR, Status.FAILED]

#: the status rule, as the report and the README state it (one rule for every claim; :func:`summarize` applies it)
STATUS_RULE = (
    "A claim's status is computed from its methods' statuses, the strongest first: (1) one refuting method makes "
    "the claim refuted; (2) else a crashed method makes it error; (3) else an undecided (failed) method, or a "
    "declared method that is not implemented (pending), makes it failed: an undecided part is not a pass; "
    "(4) else certified when every method that ran certified, or when the claim's certifying methods (each proves "
    "the whole claim on its own) certified and the others, numerical cross-checks, agreed; (5) else verified; "
    "(6) skipped when no method ran. A method's own status says what it decided: a lower bound on the value "
    "refutes a claimed value only where it exceeds it beyond tolerance, and where it lies below it is no evidence "
    "either way.")

#: the erratum rule (``CLAIMS.md``, Printed versus derived): how an erratum's kind relates to its claim's status
ERRATUM_RULE = (
    "A claim is refuted when a counterexample lies within the hypotheses the paper states for it (in its statement or "
    "the standing assumptions of its section), at parameters the paper admits. A refuted claim carries at least one "
    "erratum of kind false, when a counterexample lies where the paper uses the claim (a result that rests on it is "
    "affected), or of kind hypothesis, when every counterexample lies outside the uses (adding the missing hypothesis "
    "restores the claim and changes no use). A claim that is not refuted may carry hypothesis errata (its proof needs "
    "an assumption the paper leaves implicit but every admissible instance satisfies), and any claim typo and "
    "notation errata (they change nothing once corrected); an erratum of kind false names a refuted claim. A corrected "
    "statement (<id>-corrected) is the toolkit's own: refuted, it carries its counterexample and no erratum. A breach "
    "within one claim's record makes that claim error; one across claims is listed in results.json under "
    "run.rule_violations.")

#: the erratum kinds that can carry a refutation
REFUTING_KINDS = ("false", "hypothesis")


#: the empty-sample rule: no pass over nothing
EMPTY_SAMPLE_RULE = (
    "A sampled method (one that judges a finite set of states, games or grid points; the catalogue names them, and a "
    "method that reports a count is one) decides nothing when it judged none or did not say how many: its verified or "
    "certified becomes failed (undecided), with the reason. A refutation needs only its witness.")


#: the strength rule: a weaker check deviates, whatever its status
STRENGTH_RULE = (
    "The catalogue pins the strength of every sampled method per run depth: its sample floor (the count the seeded "
    "check judges; fewer is a dropped case or a shrunk set) and, where the evidence records the method's power, the "
    "smallest displacement of each tested object that its sample detects (larger, beyond one step of the power "
    "ladder, is a check gone blind to errors it used to show). A method that ran with fewer samples than its floor, "
    "without a count, without its power figure, or detecting an object only from a larger displacement than pinned "
    "deviates, whatever its status. So does one that judged with a looser tolerance than pinned, or whose sample, "
    "measured, covers less than pinned: a smaller count of cases (relations, headings), a narrower span of a range "
    "(angles, radii), a set of played values (speeds) missing a pinned member, or a figure it did not report.")


#: the domain rule: a certificate proves what its statement needs, or it deviates (issue 27)
DOMAIN_RULE = (
    "A proven certificate record that states the domain its statement needs (needs, computed independently of the "
    "certificate's set-up) must prove all of it: the union of the boxes it proved (covers, else its domain) must "
    "contain the needed box, decided exactly (endpoints as exact rationals; an Arb ball's need widened, its proof "
    "narrowed by the radius). A proof over less deviates, whatever its verdict.")


def domain_deviations(record: Mapping[str, Any]) -> list[tuple[str, str, str]]:
    """The certificates of a claim's record (``results.json``) that prove less than their statements need
    (:data:`DOMAIN_RULE`, :func:`verify.core.domains.domain_problems`).

    ``(method, what, "the needed domain")`` triples, one per shortfall of a ``proven`` record of
    ``evidence["certificates"]``. None for a claim skipped because a hypothesis fails.
    """
    if record.get("hypothesis_failed"):
        return []
    certs = (record.get("evidence") or {}).get("certificates") or ()
    return [(str(c.get("method")), why, "the needed domain") for c in certs if isinstance(c, Mapping)
            for why in domain_problems(c)]


def empty_sample_problem(method: MethodResult, sampled: Iterable[str] = ()) -> str | None:
    """Why ``method``'s pass is no verdict under :data:`EMPTY_SAMPLE_RULE` (``None`` if it stands): a ``verified`` or
    ``certified`` from zero samples, or from a method named in ``sampled`` that reported no count."""
    if method.status not in (Status.VERIFIED, Status.CERTIFIED):
        return None
    if method.samples == 0:
        return f"it judged 0 samples: a {method.status} over nothing is no verdict"
    if method.samples is None and method.name in set(sampled):
        return f"a sampled method that did not report how many samples it judged: a {method.status} of unknown extent"
    return None


def apply_empty_sample_rule(methods: Iterable[MethodResult], sampled: Iterable[str] = ()) -> list[MethodResult]:
    """``methods`` with every pass that :func:`empty_sample_problem` refuses turned ``failed``, the reason appended."""
    sampled = tuple(sampled)
    out = []
    for m in methods:
        why = empty_sample_problem(m, sampled)
        out.append(m if why is None else replace(m, status=Status.FAILED, detail=f"{m.detail} [undecided: {why}]"))
    return out


def summarize(methods: Iterable[MethodResult], certifying: Iterable[str] = (), pending: Iterable[str] = ()) -> Status:
    """The strongest honest summary of a claim's methods (``CLAIMS.md``, Statuses; :data:`STATUS_RULE`).

    One refuting method makes the claim ``refuted``; then ``error``, then ``failed`` (an undecided
    method, or a ``pending`` one: declared but not implemented, listed as ``skipped``). Otherwise
    ``certified`` if every method that ran certified, or if the claim names ``certifying`` methods (those
    that prove the whole claim on their own) and all of them certified, the other methods being numerical
    cross-checks that agreed; ``verified`` if the methods that ran certified or verified; ``skipped`` if no
    method ran.
    """
    methods = list(methods)
    waiting = set(pending)
    ran = [m.status for m in methods if m.status is not Status.SKIPPED]
    for bad in _SEVERITY:
        if bad in ran:
            return bad
    if any(m.name in waiting and m.status is Status.SKIPPED for m in methods):
        return Status.FAILED
    if not ran:
        return Status.SKIPPED
    if all(s is Status.CERTIFIED for s in ran):
        return Status.CERTIFIED
    cert = set(certifying)
    if cert and all(any(m.name == c and m.status is Status.CERTIFIED for m in methods) for c in cert):
        return Status.CERTIFIED
    return Status.VERIFIED


def erratum_rule_problems(claim_id: str, status: Status | str, errata: Iterable["Erratum"],
                          corrected: bool = False) -> list[str]:
    """What in one claim's record breaks :data:`ERRATUM_RULE` (empty when nothing does).

    Only the errata about ``claim_id`` itself count here; an erratum a check records about another
    claim is checked across the run by :func:`rule_violations`. A ``corrected`` statement is the
    toolkit's, not the paper's: refuted, it carries its counterexample in its methods, and no erratum.
    """
    status = Status(status)
    own = [e for e in errata if (e.claim or claim_id) == claim_id]
    problems = []
    if status is Status.REFUTED and not corrected and not any(e.kind in REFUTING_KINDS for e in own):
        kinds = ", ".join(sorted({e.kind for e in own})) or "none"
        problems.append(f"{claim_id!r} is refuted but records no erratum of kind false or hypothesis (kinds: {kinds})")
    if status is not Status.REFUTED and any(e.kind == "false" for e in own):
        problems.append(f"{claim_id!r} records an erratum of kind false but its status is {status}")
    return problems


def rule_violations(records: Mapping[str, Mapping[str, Any]]) -> list[str]:
    """The breaches of :data:`ERRATUM_RULE` across a run's claim records (``results.json`` ``claims``).

    An erratum of kind ``false`` that one claim's check records about another claim must name a claim
    that ended ``refuted`` in the run (claims not in the run are not judged).
    """
    out = []
    for cid, rec in records.items():
        for e in rec.get("errata") or ():
            about = e.get("claim") or cid
            if about != cid and e.get("kind") == "false" and about in records \
                    and records[about].get("status") != str(Status.REFUTED):
                out.append(f"{cid!r} records an erratum of kind false about {about!r}, which ended "
                           f"{records[about].get('status')}")
    return out


def method_deviations(record: Mapping[str, Any]) -> list[tuple[str, str, str]]:
    """The methods of a claim's record (``results.json``) that ended otherwise than pinned in ``expected_methods``.

    ``(name, status, expected)`` triples, in the pinned order; a pinned method the record does not report counts as
    ``skipped``. Then the methods weaker than pinned (:func:`strength_deviations`, ``(name, what, floor)``): a weaker
    check is a deviation whatever its status. None for a claim skipped because a hypothesis fails for the parameters
    (no method ran, correctly).
    """
    if record.get("hypothesis_failed"):
        return []
    ran = {m.get("name"): m.get("status") for m in record.get("methods") or () if isinstance(m, Mapping)}
    return [(name, ran.get(name, "skipped"), exp) for name, exp in (record.get("expected_methods") or {}).items()
            if ran.get(name, "skipped") != exp] + strength_deviations(record) + domain_deviations(record)


def power_slack(entry: Mapping[str, Any]) -> float:
    """How much larger than its pinned floor a power figure may come out: one step of its ladder's refinement,
    ``10 ** (1 / (per_decade 2^refine))`` (a rounding change can move the search by a rung; a weaker check moves it by
    many). 1 when the entry names no ladder."""
    ladder = entry.get("ladder") if isinstance(entry, Mapping) else None
    try:
        return 10 ** (1 / (float(ladder["per_decade"]) * 2 ** float(ladder["refine"]))) * (1 + 1e-9)
    except (TypeError, KeyError, ValueError, ZeroDivisionError):
        return 1.0 + 1e-9


def strength_deviations(record: Mapping[str, Any]) -> list[tuple[str, str, str]]:
    """The methods of a claim's record (``results.json``) that ran weaker than pinned (:data:`STRENGTH_RULE`).

    ``(name, what, pinned)`` triples: a method that ran (not ``skipped``) with fewer ``samples`` than its
    ``expected_samples`` floor or with no count, or whose ``evidence["power"]`` entry is missing or detects an object of
    ``expected_power`` only from a larger displacement than pinned (beyond :func:`power_slack`), or not at all. A floor
    of 0 or a pinned ``None`` displacement asks nothing. None for a claim skipped because a hypothesis fails.
    """
    if record.get("hypothesis_failed"):
        return []
    ran = {m.get("name"): m for m in record.get("methods") or () if isinstance(m, Mapping)
           and m.get("status") != "skipped"}
    out = bound_deviations(record, ran)
    for name, floor in (record.get("expected_samples") or {}).items():
        if name not in ran or not floor:
            continue
        got = ran[name].get("samples")
        if got is None:
            out.append((name, "weaker than pinned: no sample count", f"floor {floor}"))
        elif got < floor:
            out.append((name, f"weaker than pinned: {got} samples", f"floor {floor}"))
    power = (record.get("evidence") or {}).get("power") or {}
    for name, objects in (record.get("expected_power") or {}).items():
        if name not in ran or not any(eps is not None for eps in objects.values()):
            continue
        entry = power.get(name)
        if not isinstance(entry, Mapping):
            out.append((name, "weaker than pinned: no power figure", f"{len(objects)} power floor(s)"))
            continue
        slack = power_slack(entry)
        for obj, eps in objects.items():
            if eps is None:
                continue
            got = entry.get(obj)
            if not isinstance(got, (int, float)) or isinstance(got, bool):
                out.append((name, f"weaker than pinned: {obj} not detected", f"floor {eps:.4g}"))
            elif got > eps * slack:
                out.append((name, f"weaker than pinned: {obj} detected only from {got:.4g}", f"floor {eps:.4g}"))
    return out


#: the relative slack of a pinned tolerance or coverage figure: the pins are printed to 10 significant digits
_BOUND_SLACK = 1e-9


def _fmt(v: Any) -> str:
    if isinstance(v, Mapping):
        return "[" + ", ".join("?" if v.get(k) is None else f"{v[k]:.6g}" for k in ("min", "max")) + "]"
    if isinstance(v, (list, tuple)):
        return "{" + ", ".join(f"{x:.6g}" if isinstance(x, float) else str(x) for x in v) + "}"
    return f"{v:.6g}" if isinstance(v, float) else str(v)


def _num(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _covers(got: Any, pin: Any) -> str | None:
    """Why the measured coverage figure ``got`` covers less than ``pin`` (``None`` if it covers as much)."""
    if _num(pin):
        if not _num(got):
            return "not measured"
        return None if got >= pin - _BOUND_SLACK * max(1.0, abs(pin)) else f"only {_fmt(got)}"
    if isinstance(pin, Mapping):
        if not (isinstance(got, Mapping) and all(_num(got.get(k)) for k in ("min", "max"))):
            return "not measured" if not isinstance(got, Mapping) else "spans nothing"
        lo, hi = pin["min"], pin["max"]
        s = _BOUND_SLACK * max(1.0, abs(lo), abs(hi))
        return None if got["min"] <= lo + s and got["max"] >= hi - s else f"spans only {_fmt(got)}"
    if not isinstance(got, (list, tuple)):
        return "not measured"

    def has(v):
        return any(g == v if isinstance(v, str) or isinstance(g, str)
                   else abs(g - v) <= _BOUND_SLACK * max(1.0, abs(v)) for g in got)
    missing = [v for v in pin if not has(v)]
    return f"lacks {_fmt(missing)}" if missing else None


def bound_deviations(record: Mapping[str, Any], ran: Mapping[str, Mapping[str, Any]] | None = None
                     ) -> list[tuple[str, str, str]]:
    """The methods of a claim's record that judged with a looser tolerance or covered less than pinned
    (:data:`STRENGTH_RULE`), as ``(name, what, pinned)`` triples.

    ``expected_tolerance`` (method -> name -> largest admissible tolerance) against the method's reported
    ``tolerance``; ``expected_coverage`` (method -> name -> least figure: a number, a span ``{min, max}`` or a set,
    :mod:`verify.core.coverage`) against its measured ``coverage``. A figure not reported deviates; a method that did
    not run (``skipped``) has nothing to lose. ``ran``: the record's methods that ran, by name (computed if omitted).
    None for a claim skipped because a hypothesis fails.
    """
    if record.get("hypothesis_failed"):
        return []
    if ran is None:
        ran = {m.get("name"): m for m in record.get("methods") or () if isinstance(m, Mapping)
               and m.get("status") != "skipped"}
    out = []
    for name, pins in (record.get("expected_tolerance") or {}).items():
        if name not in ran:
            continue
        got = ran[name].get("tolerance") or {}
        for key, tol in pins.items():
            g = got.get(key)
            if not _num(g):
                out.append((name, f"weaker than pinned: tolerance {key} not reported", f"at most {_fmt(tol)}"))
            elif g > tol + _BOUND_SLACK * max(abs(tol), 1e-300):
                out.append((name, f"weaker than pinned: tolerance {key} {_fmt(g)}", f"at most {_fmt(tol)}"))
    for name, pins in (record.get("expected_coverage") or {}).items():
        if name not in ran:
            continue
        got = ran[name].get("coverage") or {}
        for key, pin in pins.items():
            why = _covers(got.get(key), pin)
            if why:
                out.append((name, f"weaker than pinned: {key} {why}", f"at least {_fmt(pin)}"))
    return out


def deviates(record: Mapping[str, Any]) -> bool:
    """Whether a claim's record (``results.json``) ended otherwise than the catalogue expects.

    The one rule, for the runner's exit code, the command line's table and the report: the
    status differs from ``expected``, or a method's status differs from its pinned
    ``expected_methods`` entry (:func:`method_deviations`). A claim skipped because one of its hypotheses fails for
    the parameters is a correct answer, not a deviation, unless the independent judgment of that hypothesis
    (``hypothesis_recheck``: its re-check, or at the paper's own parameters the catalogue's expectation that every
    claim applies) says it holds: then the hypothesis test is wrong and the skip is a deviation like any other. A
    skip the re-check alone asked for (``hypothesis_recheck`` ``fails`` without ``hypothesis_failed``: the test said
    the hypothesis holds) deviates as a skip.
    """
    if record.get("hypothesis_failed") and record.get("hypothesis_recheck") != "holds":
        return False
    return record.get("status") != record.get("expected") or bool(method_deviations(record))


def _domain_self_test(ok: Mapping[str, Any]) -> list[str]:
    """The controls of :data:`DOMAIN_RULE` on a record that otherwise matches: equal ends and touching boxes pass; a
    ball straddling the needed end, a gap between boxes, a shorter box fail; an undecided certificate is not judged."""
    def rec(needs, covers, verdict="proven"):
        c = {"method": "a", "kind": "point", "verdict": verdict, "domain": {}, "needs": needs, "covers": covers}
        return {**ok, "evidence": {**ok["evidence"], "certificates": [c]}}
    pi = "[3.141592653589793 +/- 3.39e-16]"
    cases = [(rec({"w": ["0", "1"]}, [{"w": ["0", "1"]}]), False),
             (rec({"w": ["0", "1"]}, [{"w": ["0", "1/2"]}, {"w": ["1/2", "1"]}]), False),
             (rec({"w": ["0", "1"]}, [{"w": ["0", "1/2"]}, {"w": ["5/8", "1"]}]), True),
             (rec({"w": ["0", pi]}, [{"w": ["0", "3.141592653589793"]}]), True),
             (rec({"w": ["0", pi]}, [{"w": ["0", "22/7"]}]), False),
             (rec({"w": ["0", "1"], "t": ["0", "1"]}, [{"w": ["0", "1"], "t": ["0", "1/2"]},
                                                      {"w": ["1/4", "1"], "t": ["1/2", "1"]}]), True),
             (rec({"w": ["0", "1"]}, [{"w": ["0", "1/2"]}], verdict="undecided"), False),
             # per part: each inequality must cover the need on its own; a proof of no part covers nothing
             (rec({"w": ["0", "1"]}, {"a": [{"w": ["0", "1"]}], "b": [{"w": ["0", "1/2"]}]}), True),
             (rec({"w": ["0", "1"]}, {"a": [{"w": ["0", "1"]}], "b": [{"w": ["0", "1"]}]}), False),
             (rec({"w": ["0", "1"]}, {}), True)]
    return [f"domain case {i}: deviates {deviates(r)!r} (expected {want!r})" for i, (r, want) in enumerate(cases)
            if deviates(r) is not want]


class RuleSelfTestError(AssertionError):
    """:func:`rule_self_test` found the status or deviation rule giving a wrong answer on a known case."""


def rule_self_test() -> None:
    """The negative and positive controls of the registry's own rules: :func:`summarize`,
    :func:`apply_empty_sample_rule`, :func:`deviates`, :func:`method_deviations`, :func:`strength_deviations` and
    :func:`bound_deviations` and :func:`domain_deviations` on
    known cases (each a line of :data:`STATUS_RULE`; a hypothesis skip that the independent re-check contradicts
    deviates). The runner calls it before a run;
    a broken rule would otherwise judge every claim, including itself. Raises :class:`RuleSelfTestError`."""
    def m(*pairs):
        return [MethodResult(n, st, "control") for n, st in pairs]
    C, V, R, F, E, S = Status.CERTIFIED, Status.VERIFIED, Status.REFUTED, Status.FAILED, Status.ERROR, Status.SKIPPED
    cases = [
        (summarize(m(("a", C), ("b", V))), V), (summarize(m(("a", C), ("b", V)), certifying=("a",)), C),
        (summarize(m(("a", C), ("b", C))), C), (summarize(m(("a", C), ("b", R))), R),
        (summarize(m(("a", E), ("b", R))), R), (summarize(m(("a", E), ("b", F))), E),
        (summarize(m(("a", V), ("b", F))), F), (summarize(m(("a", S))), S),
        (summarize(m(("a", V), ("b", S)), pending=("b",)), F), (summarize(m(("a", V), ("b", F)), certifying=("a",)), F),
    ]
    empty = [MethodResult("a", V, "control", 0), MethodResult("b", C, "control", 0), MethodResult("c", V, "control"),
             MethodResult("d", V, "control", 3), MethodResult("e", R, "control", 0)]
    cases += [(m.status, want) for m, want in zip(apply_empty_sample_rule(empty, sampled=("c",)), (F, F, F, V, R))]
    cases += [(summarize(apply_empty_sample_rule(m(("a", C)) + [MethodResult("b", V, "control", 0)])), F)]
    wrong = [f"case {i}: {got} (expected {want})" for i, (got, want) in enumerate(cases) if got is not want]
    rec = {"status": "refuted", "expected": "refuted", "expected_methods": {"a": "verified", "b": "refuted"},
           "methods": [{"name": "a", "status": "verified"}, {"name": "b", "status": "refuted"}]}
    bad = {**rec, "methods": [{"name": "a", "status": "failed"}, {"name": "b", "status": "refuted"}]}
    checks = [(deviates(rec), False), (deviates(bad), True), (method_deviations(bad), [("a", "failed", "verified")]),
              (deviates({"status": "failed", "expected": "certified"}), True),
              (deviates({"status": "skipped", "expected": "certified", "hypothesis_failed": True}), False),
              (deviates({"status": "skipped", "expected": "certified", "hypothesis_failed": True,
                         "hypothesis_recheck": "fails"}), False),
              # a skip the independent re-check (or the catalogue's expectation) contradicts is no correct answer
              (deviates({"status": "skipped", "expected": "certified", "hypothesis_failed": True,
                         "hypothesis_recheck": "holds"}), True),
              (deviates({"status": "skipped", "expected": "verified", "hypothesis_recheck": "fails"}), True),
              (deviates({"status": "skipped", "expected": "certified"}), True)]
    wrong += [f"deviation case {i}: {got!r} (expected {want!r})" for i, (got, want) in enumerate(checks) if got != want]
    ladder = {"lo": 1e-6, "hi": 1e-1, "per_decade": 2, "refine": 4}
    strong = {"status": "verified", "expected": "verified", "expected_methods": {"a": "verified"},
              "expected_samples": {"a": 40}, "expected_power": {"a": {"x": 0.02, "y": None}},
              "methods": [{"name": "a", "status": "verified", "samples": 40}],
              "evidence": {"power": {"a": {"x": 0.02, "y": None, "ladder": ladder}}}}

    def weak(samples=40, x=0.02):
        return {**strong, "methods": [{"name": "a", "status": "verified", "samples": samples}],
                "evidence": {"power": {"a": {"x": x, "y": None, "ladder": ladder}}}}
    strength = [(deviates(strong), False), (deviates(weak(samples=10)), True),
                (method_deviations(weak(samples=10)), [("a", "weaker than pinned: 10 samples", "floor 40")]),
                (deviates(weak(samples=None)), True), (deviates(weak(samples=400)), False),
                (deviates(weak(x=0.1)), True), (deviates(weak(x=None)), True), (deviates(weak(x=0.021)), False),
                (deviates({**strong, "evidence": {}}), True),
                (deviates({**weak(samples=10, x=0.1), "hypothesis_failed": True, "status": "skipped",
                           "expected": "skipped"}), False)]
    wrong += [f"strength case {i}: {got!r} (expected {want!r})" for i, (got, want) in enumerate(strength) if got != want]
    # tolerance and coverage at an equal count: a looser tolerance, a shrunk span, a thinner set, fewer cases
    pins = {"expected_tolerance": {"a": {"rel": 1e-8}},
            "expected_coverage": {"a": {"angle": {"min": -3.0, "max": 3.0}, "speeds": [0.3, 0.6], "cases": 14}}}

    def bound(rel=1e-8, angle=(-3.0, 3.0), speeds=(0.3, 0.6), cases=14):
        cov = {"angle": {"min": angle[0], "max": angle[1]}, "speeds": list(speeds), "cases": cases}
        return {**strong, **pins, "methods": [{"name": "a", "status": "verified", "samples": 40,
                                               "tolerance": {"rel": rel}, "coverage": cov}]}
    bounds = [(deviates(bound()), False), (deviates(bound(rel=1e-9, angle=(-3.1, 3.1), cases=20)), False),
              (deviates(bound(rel=1e-7)), True), (deviates(bound(angle=(0.0, 1.5))), True),
              (deviates(bound(angle=(-3.0, 2.9))), True), (deviates(bound(speeds=(0.6,))), True),
              (deviates(bound(cases=0)), True), (deviates({**bound(), "methods": [{"name": "a", "status": "verified",
                                                                              "samples": 40}]}), True),
              (bound_deviations(bound(rel=1e-7)), [("a", "weaker than pinned: tolerance rel 1e-07", "at most 1e-08")])]
    wrong += [f"bound case {i}: {got!r} (expected {want!r})" for i, (got, want) in enumerate(bounds) if got != want]
    wrong += _domain_self_test(strong)
    if wrong:
        raise RuleSelfTestError("the registry's status or deviation rule is broken: " + "; ".join(wrong))
