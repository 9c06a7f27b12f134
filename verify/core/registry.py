"""Claims and the registry that maps each catalogue id to its check.

A *claim* is one statement of a paper, keyed by its catalogue id. A *check* is a small function registered
under that id: it receives a :class:`~verify.core.context.Context` and returns an
:class:`~verify.core.records.Outcome` holding one method result per method that decided it, the evidence, the
errata it found and the figures it drew. The registry knows the claims' declared dependencies and orders them,
the hypotheses claims may require (registered by the paper's catalogue) and the paper's title.
Paper-neutral (``verify.core``): the paper's claims are registered by the modules an installed distribution
names under the entry-point group :data:`CLAIM_PLUGINS` (:func:`load_claims`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import import_module, metadata
from typing import Any, Callable, Iterable, Mapping

from verify.core.context import Check
from verify.core.evidence import KeyFigureValue
from verify.core.findings import Finding
from verify.core.status import Status

__all__ = ["UnknownClaimError", "HypothesisNotMet", "KeyFigure", "Claim", "Registry", "REGISTRY", "key_figure",
           "check", "Hypothesis", "Recheck", "HypothesisVerdict", "CLAIM_PLUGINS", "load_claims"]

#: the entry-point group whose modules register claims and checks when imported
CLAIM_PLUGINS = "verify.claims"


class UnknownClaimError(KeyError):
    """An id that is not in the claim catalogue."""

    def __str__(self) -> str:
        return str(self.args[0])


class HypothesisNotMet(Exception):
    """Raised by a check whose hypotheses fail for the given parameters; the claim is ``skipped``."""


@dataclass(frozen=True)
class KeyFigure:
    """The one number that sums up a claim's run at one parameter point, for the claim atlas.

    Attributes
    ----------
    name : str
        What the number is, in the paper's terms (``"phi*"``, ``"Omega's area"``).
    unit : str
        Its unit (``"deg"``, ``"l^2"``, ``"l/Vp"``), ``""`` for a pure number.
    read : callable
        ``read(evidence, params) -> float | None``: the number from the claim's evidence (``None`` where the
        run does not give one, for example a skipped run).
    """

    name: str
    unit: str
    read: Callable[[Mapping[str, Any], Any], "float | None"]

    def value(self, evidence: Mapping[str, Any], params: Any) -> float | None:
        """The number for one run, ``None`` if the evidence has none (a reader that fails says so by raising)."""
        if not evidence:
            return None
        v = self.read(evidence, params)
        if v is None:
            return None
        v = float(v)
        return v if math.isfinite(v) else None

    def figure(self, evidence: Mapping[str, Any], params: Any) -> KeyFigureValue:
        """The typed key figure of one run (:class:`~verify.core.evidence.KeyFigureValue`): name, unit and
        :meth:`value`."""
        return KeyFigureValue(self.name, self.unit, self.value(evidence, params))


@dataclass
class Claim:
    """A catalogue entry: id, title, the paper's location and statement, dependencies, expectation.

    ``expected`` is the status the toolkit is expected to end with for the default
    parameters; ``expected_reason`` says why when it is not ``certified``/``verified``.
    ``methods`` declares every method name the check may report (a check reporting another is an ``error``).
    ``requires`` names hypotheses registered with :meth:`Registry.hypothesis` (for example ``"capture"``):
    where one fails for the parameters, the claim is ``skipped`` with the hypothesis's reason.
    ``pending`` names declared methods that no check implements yet, ``pending_detail`` says why.
    ``certifying`` names the declared methods that prove the whole claim on their own (see :func:`summarize`).
    ``expected_at`` overrides ``expected`` at a run depth (``(("thorough", Status.REFUTED),)``): for a check whose
    default grids cannot decide what its finest ones do (see :meth:`expected_for`).
    ``corrects`` names the claim this one corrects (``CLAIMS.md``, Corrected statements): a claim ``<id>-corrected``
    states the strongest corrected form of the refuted claim ``<id>`` that the evidence supports.
    ``general`` marks a claim the paper states for general parameters (the claim atlas maps it); ``key_figure``
    is the number that sums up one of its runs (attached with :func:`key_figure`, beside the check).
    ``expected_methods`` pins each method's expected status for the default parameters (``(name, status)`` pairs) and
    ``expected_methods_at`` overrides one at a depth (``(depth, name, status)``): a run deviates when a method does, not
    only when the claim does (:func:`deviates`), so a refuted claim's confirming parts stay pinned as such.
    ``sampled`` names the declared methods that judge a finite sample (states, games, grid points): each must report
    how many it judged, and a pass over none is undecided (:data:`verify.core.rules.EMPTY_SAMPLE_RULE`).
    ``sample_floors`` pins a sampled method's smallest admissible sample count at the default depth (``(name, n)``)
    and ``sample_floors_at`` at another (``(depth, name, n)``); ``power_floors`` pins the largest admissible smallest
    detected displacement of each object a method's power figure tests (``(method, object, eps)``, ``eps`` ``None``:
    not pinned, the figure detects nothing on its ladder) and ``power_floors_at`` per depth: a check weaker than
    pinned deviates whatever its status (:data:`verify.core.rules.STRENGTH_RULE`; thorough falls back to default).
    ``tolerance_pins`` pins the largest admissible tolerance a sampled method judges with (``(method, name, tol)``)
    and ``coverage_pins`` the least it must cover (``(method, name, figure)``: a number, a span ``{"min", "max"}`` or
    a list, :mod:`verify.core.coverage`), each with a per-depth ``_at`` variant (:func:`verify.core.rules.bound_deviations`).
    """

    id: str
    title: str
    location: str
    statement: str
    section: str
    depends: tuple[str, ...] = ()
    methods: tuple[str, ...] = ()
    expected: Status = Status.SKIPPED
    expected_reason: str = ""
    requires: tuple[str, ...] = ()
    pending: tuple[str, ...] = ()
    certifying: tuple[str, ...] = ()
    expected_at: tuple[tuple[str, Status], ...] = ()
    check: Check | None = None
    pending_detail: str = ""
    cost: float = 1.0   # rough seconds at the default depth: a scheduling hint only (longest work first)
    corrects: str | None = None
    scope: tuple[tuple[str, str], ...] = ()   # (finding id, how the check keeps clear of the premise it contradicts)
    general: bool = False   # stated for general parameters: the claim atlas maps it over (rho_v, rho_d)
    key_figure: KeyFigure | None = None
    expected_methods: tuple[tuple[str, Status], ...] = ()
    expected_methods_at: tuple[tuple[str, str, Status], ...] = ()
    sampled: tuple[str, ...] = ()   # methods that judge a finite sample: each must report its count (EMPTY_SAMPLE_RULE)
    sample_floors: tuple[tuple[str, int], ...] = ()
    sample_floors_at: tuple[tuple[str, str, int], ...] = ()
    power_floors: tuple[tuple[str, str, float | None], ...] = ()
    power_floors_at: tuple[tuple[str, str, str, float | None], ...] = ()
    tolerance_pins: tuple[tuple[str, str, float], ...] = ()
    tolerance_pins_at: tuple[tuple[str, str, str, float], ...] = ()
    coverage_pins: tuple[tuple[str, str, Any], ...] = ()
    coverage_pins_at: tuple[tuple[str, str, str, Any], ...] = ()

    @property
    def run_after(self) -> tuple[str, ...]:
        """The claims whose runs come first: the dependencies, and the claim this one corrects (a corrected statement
        may reuse its solves; it does not rest on it, so it is not a dependency of the consequence map)."""
        return self.depends + ((self.corrects,) if self.corrects and self.corrects not in self.depends else ())

    def undeclared(self, names: Iterable[str]) -> list[str]:
        """The names among ``names`` that are not declared :attr:`methods` of this claim (each once, in order)."""
        return [n for n in dict.fromkeys(names) if n not in self.methods]

    def expected_for(self, depth: str = "default") -> Status:
        """The expected status in a run of ``depth`` (``quick``, ``default``, ``thorough``)."""
        return dict(self.expected_at).get(depth, self.expected)

    def expected_methods_for(self, depth: str = "default") -> dict[str, Status]:
        """Each pinned method's expected status in a run of ``depth`` (``quick``, ``default``, ``thorough``)."""
        out = dict(self.expected_methods)
        out.update({name: st for d, name, st in self.expected_methods_at if d == depth})
        return out

    def sample_floors_for(self, depth: str = "default") -> dict[str, int]:
        """Each pinned sampled method's smallest admissible sample count in a run of ``depth``
        (:data:`verify.core.rules.STRENGTH_RULE`; ``thorough`` falls back to the default floor)."""
        out = dict(self.sample_floors)
        out.update({name: n for d, name, n in self.sample_floors_at if d == depth})
        return out

    def power_floors_for(self, depth: str = "default") -> dict[str, dict[str, float | None]]:
        """``method -> object -> eps``: the largest admissible smallest detected displacement of each object a
        method's power figure tests, in a run of ``depth`` (``thorough`` falls back to the default floor)."""
        out: dict[str, dict[str, float | None]] = {}
        for method, obj, eps in self.power_floors:
            out.setdefault(method, {})[obj] = eps
        for d, method, obj, eps in self.power_floors_at:
            if d == depth:
                out.setdefault(method, {})[obj] = eps
        return out

    @staticmethod
    def _nested(base, at, depth: str) -> dict[str, dict[str, Any]]:
        out: dict[str, dict[str, Any]] = {}
        for method, name, v in base:
            out.setdefault(method, {})[name] = v
        for d, method, name, v in at:
            if d == depth:
                out.setdefault(method, {})[name] = v
        return out

    def tolerance_pins_for(self, depth: str = "default") -> dict[str, dict[str, float]]:
        """``method -> name -> tol``: the largest admissible tolerance of each pinned method in a run of ``depth``
        (``thorough`` falls back to the default pin)."""
        return self._nested(self.tolerance_pins, self.tolerance_pins_at, depth)

    def coverage_pins_for(self, depth: str = "default") -> dict[str, dict[str, Any]]:
        """``method -> name -> figure``: the least coverage of each pinned method in a run of ``depth``
        (``thorough`` falls back to the default pin)."""
        return self._nested(self.coverage_pins, self.coverage_pins_at, depth)

    def strength_pins(self, depth: str = "default") -> dict[str, Any]:
        """The strength pins at ``depth`` as the claim's ``results.json`` entry carries them (``expected_samples``,
        ``expected_power``, ``expected_tolerance``, ``expected_coverage``; each left out when nothing is pinned): what
        :func:`verify.core.rules.strength_deviations` compares a run with."""
        samples, power = self.sample_floors_for(depth), self.power_floors_for(depth)
        tol, cov = self.tolerance_pins_for(depth), self.coverage_pins_for(depth)
        return {**({"expected_samples": samples} if samples else {}), **({"expected_power": power} if power else {}),
                **({"expected_tolerance": tol} if tol else {}), **({"expected_coverage": cov} if cov else {})}

    def metadata(self) -> dict[str, Any]:
        """The parts of the claim that go into ``results.json`` beside its result."""
        return {"title": self.title, "location": self.location, "statement": self.statement,
                "section": self.section, "depends": list(self.depends),
                "planned_methods": list(self.methods), "pending": list(self.pending),
                "expected_reason": self.expected_reason,
                **({"expected_at": {d: str(st) for d, st in self.expected_at}} if self.expected_at else {}),
                **({"corrects": self.corrects} if self.corrects else {}),
                **({"scope": dict(self.scope)} if self.scope else {})}


Hypothesis = Callable[[Any], "str | None"]
#: an independent re-check of a hypothesis: ``recheck(params) -> (holds, how)``, decided by another computation than
#: the hypothesis test (exact arithmetic, interval balls), ``how`` one sentence saying how it decided
Recheck = Callable[[Any], "tuple[bool, str]"]


@dataclass(frozen=True)
class HypothesisVerdict:
    """One required hypothesis judged for one parameter set (:meth:`Registry.judge`).

    ``reason`` is the hypothesis test's reason it fails (``None``: the test says it holds); ``recheck`` the
    independent judgment, ``"holds"``, ``"fails"`` or ``None`` where there is none: the registered re-check's answer,
    except at the reference parameters (:meth:`Registry.set_reference`), where the catalogue's expectation that every
    claim applies decides (``"holds"``); ``how`` says what decided it (the re-check's sentence, or the expectation).
    """

    name: str
    reason: str | None
    recheck: str | None = None
    how: str = ""

    @property
    def test_fails(self) -> bool:
        """Whether the hypothesis test says the hypothesis fails."""
        return bool(self.reason)

    @property
    def disagrees(self) -> bool:
        """Whether the independent judgment contradicts the test (a wrong hypothesis test, or a wrong catalogue)."""
        return self.recheck is not None and (self.recheck == "fails") != self.test_fails


class Registry:
    """The ordered set of claims; ids are the public contract.

    Parameters
    ----------
    paper : str
        The title of the paper the claims come from (written into ``results.json``).

    The registry also holds the named hypotheses claims may require (:meth:`hypothesis`):
    the catalogue registers them, so the runner needs no knowledge of the paper.
    """

    def __init__(self, paper: str = "") -> None:
        self._claims: dict[str, Claim] = {}
        self._hypotheses: dict[str, Hypothesis] = {}
        self._rechecks: dict[str, Recheck] = {}
        self._reference: Any = None
        self._findings: dict[str, Finding] = {}
        self._reproducers: dict[str, Any] = {}
        self.paper = paper
        self._canonical: Callable[[Any], Any] | None = None
        self.units = ""

    def set_canonical(self, canonical: Callable[[Any], Any], units: str) -> None:
        """Declare the canonical form of the parameters: ``canonical(params)`` is the same problem in the units the
        checks work in (a paper's dimensionless form), and ``units`` says what they are. The runner hands every
        check and hypothesis this form and keys the cache by it, so a verdict cannot depend on the units the user
        chose; ``results.json`` keeps the given parameters and records the canonical ones beside them."""
        self._canonical, self.units = canonical, units

    def canonical(self, params: Any) -> Any:
        """``params`` in the canonical form declared by :meth:`set_canonical` (unchanged if none is declared)."""
        return params if self._canonical is None else self._canonical(params)

    def add(self, claim: Claim) -> Claim:
        """Declare a claim; ids are unique, ``certifying`` and ``pending`` name declared methods."""
        if claim.id in self._claims:
            raise ValueError(f"claim {claim.id!r} declared twice")
        if len(set(claim.methods)) != len(claim.methods):
            raise ValueError(f"claim {claim.id!r} declares a method twice: {', '.join(claim.methods)}")
        pinned = [n for n, _ in claim.expected_methods] + [n for _, n, _ in claim.expected_methods_at]
        for role, names in (("certifying", claim.certifying), ("pending", claim.pending),
                            ("expected_methods", pinned), ("sampled", claim.sampled)):
            stray = claim.undeclared(names)
            if stray:
                raise ValueError(f"claim {claim.id!r}: {role} names undeclared method(s) {', '.join(map(repr, stray))} "
                                 f"(declared: {', '.join(claim.methods) or 'none'})")
        if claim.corrects is not None and claim.id != f"{claim.corrects}-corrected":
            raise ValueError(f"claim {claim.id!r} corrects {claim.corrects!r}: its id must be {claim.corrects}-corrected")
        self._claims[claim.id] = claim
        return claim

    def reorder(self, order: Iterable[str]) -> None:
        """Put the claims in ``order`` (a paper's catalogue order, once its modules have declared them).

        ``order`` must name every declared claim exactly once and nothing else; a corrected statement must come
        after the claim it corrects. Raises ``ValueError`` otherwise.
        """
        order = list(order)
        twice = sorted({c for c in order if order.count(c) > 1})
        undeclared = [c for c in order if c not in self._claims]
        unordered = [c for c in self._claims if c not in order]
        for what, bad in (("names twice", twice), ("names undeclared claim(s)", undeclared),
                          ("leaves out declared claim(s)", unordered)):
            if bad:
                raise ValueError(f"the catalogue order {what} {', '.join(map(repr, bad))}")
        for i, cid in enumerate(order):
            corrects = self._claims[cid].corrects
            if corrects is not None and (corrects not in self._claims or order.index(corrects) > i):
                raise ValueError(f"claim {cid!r} corrects {corrects!r}, which is not declared before it")
        self._claims = {c: self._claims[c] for c in order}

    def pin_methods(self, claim_id: str, expected: Iterable[tuple[str, Status]],
                    at: Iterable[tuple[str, str, Status]] = ()) -> None:
        """Pin every declared method's expected status (:attr:`Claim.expected_methods`, per depth ``at``).

        Each declared method is pinned exactly once, and only declared methods; depths are ``quick``, ``default``
        or ``thorough``.
        """
        claim = self[claim_id]
        expected, at = tuple((n, Status(s)) for n, s in expected), tuple((d, n, Status(s)) for d, n, s in at)
        names = [n for n, _ in expected]
        stray = claim.undeclared(names + [n for _, n, _ in at])
        unpinned = [m for m in claim.methods if m not in names]
        twice = sorted({n for n in names if names.count(n) > 1})
        depths = sorted({d for d, _, _ in at} - {"quick", "default", "thorough"})
        for what, bad in (("names undeclared method(s)", stray), ("leaves method(s) unpinned", unpinned),
                          ("pins method(s) twice", twice), ("names unknown depth(s)", depths)):
            if bad:
                raise ValueError(f"claim {claim_id!r}: the method expectations {what} {', '.join(map(repr, bad))} "
                                 f"(declared: {', '.join(claim.methods) or 'none'})")
        claim.expected_methods, claim.expected_methods_at = expected, at

    def pin_strength(self, claim_id: str, samples: Iterable[tuple[str, int]] = (),
                     samples_at: Iterable[tuple[str, str, int]] = (),
                     power: Iterable[tuple[str, str, float | None]] = (),
                     power_at: Iterable[tuple[str, str, str, float | None]] = ()) -> None:
        """Pin the strength of a claim's checks (:attr:`Claim.sample_floors`, :attr:`Claim.power_floors`, per depth).

        Sample floors name ``sampled`` methods, each once per depth, counts ``>= 0``; power floors name declared
        methods, each object once per depth, ``eps > 0`` or ``None``; depths are ``quick``, ``default``, ``thorough``.
        """
        claim = self[claim_id]
        samples, samples_at = tuple((n, int(k)) for n, k in samples), tuple((d, n, int(k)) for d, n, k in samples_at)
        power = tuple((m, o, None if e is None else float(e)) for m, o, e in power)
        power_at = tuple((d, m, o, None if e is None else float(e)) for d, m, o, e in power_at)
        floors = [("default", n, k) for n, k in samples] + list(samples_at)
        unsampled = [n for _, n, _ in floors if n not in claim.sampled]
        keys = [(d, n) for d, n, _ in floors]
        twice = sorted({f"{n}@{d}" for d, n in keys if keys.count((d, n)) > 1})
        negative = [f"{n}@{d}={k}" for d, n, k in floors if k < 0]
        pw = [("default", m, o, e) for m, o, e in power] + list(power_at)
        stray = claim.undeclared(m for _, m, _, _ in pw)
        pkeys = [(d, m, o) for d, m, o, _ in pw]
        ptwice = sorted({f"{m}/{o}@{d}" for d, m, o in pkeys if pkeys.count((d, m, o)) > 1})
        bad_eps = [f"{m}/{o}@{d}={e}" for d, m, o, e in pw if e is not None and not (e > 0 and e < float("inf"))]
        depths = sorted(({d for d, *_ in samples_at} | {d for d, *_ in power_at}) - {"quick", "default", "thorough"})
        for what, bad in (("sample floors name method(s) not declared sampled", unsampled),
                          ("sample floors pin twice", twice), ("sample floors are negative", negative),
                          ("power floors name undeclared method(s)", stray), ("power floors pin twice", ptwice),
                          ("power floors are not positive numbers", bad_eps), ("strength names unknown depth(s)", depths)):
            if bad:
                raise ValueError(f"claim {claim_id!r}: the {what} {', '.join(map(repr, bad))}")
        claim.sample_floors, claim.sample_floors_at = samples, samples_at
        claim.power_floors, claim.power_floors_at = power, power_at

    def pin_bounds(self, claim_id: str, tolerance: Iterable[tuple[str, str, float]] = (),
                   tolerance_at: Iterable[tuple[str, str, str, float]] = (),
                   coverage: Iterable[tuple[str, str, Any]] = (),
                   coverage_at: Iterable[tuple[str, str, str, Any]] = ()) -> None:
        """Pin the tolerances and coverage of a claim's sampled checks (:attr:`Claim.tolerance_pins`,
        :attr:`Claim.coverage_pins`, per depth).

        Each names a declared method, each name once per depth; a tolerance is a number ``>= 0``, a coverage
        figure one of :func:`verify.core.coverage.coverage_kind`'s; depths are ``quick``, ``default``, ``thorough``.
        """
        from verify.core.coverage import coverage_problem   # lazily: it loads NumPy, which the core does not need otherwise
        claim = self[claim_id]
        tolerance, tolerance_at, coverage, coverage_at = map(list, (tolerance, tolerance_at, coverage, coverage_at))
        tol = [("default", m, n, v) for m, n, v in tolerance] + [tuple(t) for t in tolerance_at]
        cov = [("default", m, n, v) for m, n, v in coverage] + [tuple(t) for t in coverage_at]
        problems = []
        for what, pins in (("tolerance", tol), ("coverage", cov)):
            keys = [(d, m, n) for d, m, n, _ in pins]
            problems += [f"{what} {m}/{n}@{d}: not a declared method" for d, m, n in keys if m not in claim.methods]
            problems += sorted({f"{what} {m}/{n}@{d}: pinned twice" for d, m, n in keys if keys.count((d, m, n)) > 1})
            problems += [f"{what} {m}/{n}@{d}: unknown depth" for d, m, n in keys
                         if d not in ("quick", "default", "thorough")]
        problems += [f"tolerance {m}/{n}@{d}={v!r}: not a number >= 0" for d, m, n, v in tol
                     if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 <= v < float("inf")]
        problems += [f"coverage {m}/{n}@{d}: {coverage_problem(v)}" for d, m, n, v in cov if coverage_problem(v)]
        if problems:
            raise ValueError(f"claim {claim_id!r}: the bound pins are wrong: {'; '.join(problems)}")
        claim.tolerance_pins = tuple((m, n, float(v)) for m, n, v in tolerance)
        claim.tolerance_pins_at = tuple((d, m, n, float(v)) for d, m, n, v in tolerance_at)
        claim.coverage_pins = tuple((m, n, v) for m, n, v in coverage)
        claim.coverage_pins_at = tuple((d, m, n, v) for d, m, n, v in coverage_at)

    def set_reference(self, params: Any) -> None:
        """Declare the reference parameters (a paper's own): where the catalogue's expectations are pinned, so every
        claim applies there. A hypothesis skip at these parameters (in canonical form) is a deviation whatever the
        hypothesis test says (:meth:`judge`)."""
        self._reference = params

    def is_reference(self, params: Any) -> bool:
        """Whether ``params`` are the reference parameters (compared in canonical form; ``False`` if none are set)."""
        return self._reference is not None and self.canonical(params) == self.canonical(self._reference)

    def hypothesis(self, name: str, test: Hypothesis, recheck: Recheck | None = None) -> Hypothesis:
        """Register the hypothesis ``name``: ``test(params)`` returns ``None`` if it holds, else the reason it fails.

        ``recheck(params) -> (holds, how)`` decides the same hypothesis by an independent computation (exact or
        rigorous where the test is floating point): the runner compares the two (:meth:`judge`), and a skip the
        re-check contradicts is a deviation, not a correct answer (:func:`verify.core.deviates`).
        """
        if name in self._hypotheses:
            raise ValueError(f"hypothesis {name!r} registered twice")
        self._hypotheses[name] = test
        if recheck is not None:
            self._rechecks[name] = recheck
        return test

    def hypotheses(self) -> list[str]:
        """The names of the registered hypotheses."""
        return list(self._hypotheses)

    def hook_modules(self, claim: Claim) -> tuple[str, ...]:
        """The modules of the functions besides ``claim``'s check that decide its record: the hypothesis tests and
        re-checks it requires and the canonical form (a change to any of them must invalidate its cached record)."""
        fns = [self._canonical] + [f for n in claim.requires for f in (self._hypotheses.get(n), self._rechecks.get(n))]
        return tuple(dict.fromkeys(m for m in (getattr(f, "__module__", None) for f in fns if f is not None) if m))

    def recheck(self, name: str, params: Any) -> tuple[bool, str] | None:
        """The independent re-check of hypothesis ``name`` at ``params``: ``(holds, how)``, ``None`` if it has none."""
        fn = self._rechecks.get(name)
        if fn is None:
            return None
        holds, how = fn(params)
        if not isinstance(holds, bool) or not isinstance(how, str):
            raise TypeError(f"the re-check of hypothesis {name!r} returned {(holds, how)!r}, not (bool, str)")
        return holds, how

    def _test(self, claim: Claim, name: str) -> Hypothesis:
        try:
            return self._hypotheses[name]
        except KeyError:
            raise KeyError(f"claim {claim.id!r} requires the hypothesis {name!r}, which is not registered "
                           f"(registered: {', '.join(self._hypotheses) or 'none'})") from None

    def reference_verdict(self, params: Any) -> tuple[str, str] | None:
        """``("holds", why)`` at the reference parameters (every claim applies there), else ``None``."""
        if not self.is_reference(params):
            return None
        return "holds", "the catalogue expects every claim to apply at its reference parameters (the paper's own)"

    def judge(self, claim: Claim, params: Any) -> HypothesisVerdict | None:
        """The first of ``claim.requires`` whose test fails or whose independent judgment contradicts the test, or
        ``None`` if every one holds by both.

        Each hypothesis is decided twice: by its test and by its re-check (where one is registered); at the
        reference parameters the catalogue's expectation (it holds) replaces the re-check. Raises ``KeyError`` for a
        hypothesis nobody registered (a catalogue error).
        """
        reference = self.reference_verdict(params)
        for name in claim.requires:
            reason = self._test(claim, name)(params) or None
            again = self.recheck(name, params)
            if reference is not None:   # the pin decides; the re-check's own answer is said beside it
                said = f"; its re-check says it {'holds' if again[0] else 'fails'}: {again[1]}" if again else ""
                verdict = HypothesisVerdict(name, reason, reference[0], reference[1] + said)
            else:
                verdict = HypothesisVerdict(name, reason, *(("holds" if again[0] else "fails", again[1])
                                                            if again is not None else (None, "")))
            if verdict.test_fails or verdict.disagrees:
                return verdict
        return None

    def __getitem__(self, claim_id: str) -> Claim:
        try:
            return self._claims[claim_id]
        except KeyError:
            raise UnknownClaimError(
                f"unknown claim id {claim_id!r}; known ids: {', '.join(self._claims)}") from None

    def __contains__(self, claim_id: object) -> bool:
        return claim_id in self._claims

    def __iter__(self):
        return iter(self._claims.values())

    def __len__(self) -> int:
        return len(self._claims)

    def add_finding(self, finding: Finding) -> Finding:
        """Declare a finding (:class:`~verify.core.findings.Finding`): one root cause, with the claims and errata it
        explains; ids are unique. Whether each refutation and refuting erratum of a run belongs to exactly one is
        judged at the end of the run (:data:`~verify.core.findings.FINDING_RULE`)."""
        if finding.id in self._findings:
            raise ValueError(f"finding {finding.id!r} declared twice")
        self._findings[finding.id] = finding
        return finding

    def add_reproducer(self, method: str, reproducer: Any = None) -> Any:
        """Declare how a witness method's records are re-evaluated from their printed fields (a
        :data:`~verify.core.reproduce.Reproducer`; judged at the end of every run by
        :data:`~verify.core.reproduce.REPRODUCIBILITY_RULE`); one per method name. Without ``reproducer``, a
        decorator that declares the function it decorates; with it, returns it."""
        if reproducer is None:
            return lambda fn: self.add_reproducer(method, fn)
        if method in self._reproducers:
            raise ValueError(f"a reproducer for method {method!r} declared twice")
        self._reproducers[method] = reproducer
        return reproducer

    @property
    def reproducers(self) -> dict[str, Any]:
        """The declared reproducers, by witness method name."""
        return dict(self._reproducers)

    @property
    def findings(self) -> tuple[Finding, ...]:
        """The declared findings, in declaration order."""
        return tuple(self._findings.values())

    def check_findings(self) -> None:
        """Refuse (``ValueError``) a finding that names an undeclared claim (in its claims, errata, proof or
        ``premise_of``), a claim of ``premise_of`` that does not state in its scope how it keeps clear of the premise
        the finding contradicts, and a scope that names a finding which does not list the claim
        (:data:`~verify.core.findings.FINDING_RULE`)."""
        for c in self._claims.values():
            for fid, _ in c.scope:
                if fid not in self._findings or c.id not in self._findings[fid].premise_of:
                    raise ValueError(f"claim {c.id!r} states a scope about finding {fid!r}, which does not list it "
                                     "among the claims relying on the premise it contradicts (premise_of)")
        for f in self._findings.values():
            unstated = [c for c in f.premise_of if c in self._claims and f.id not in dict(self._claims[c].scope)]
            if unstated:
                raise ValueError(f"finding {f.id!r} contradicts a premise of {', '.join(unstated)}, which do(es) not "
                                 "state in its scope how its check keeps clear of it")
            stray = [c for c in (*f.explains, *f.proof[:1], *f.premise_of) if c not in self._claims]
            if stray:
                raise ValueError(f"finding {f.id!r} names undeclared claim(s): {', '.join(stray)}")
            if f.proof and f.proof[1] not in self._claims[f.proof[0]].methods:
                raise ValueError(f"finding {f.id!r}: claim {f.proof[0]!r} declares no method {f.proof[1]!r}")

    def ids(self) -> list[str]:
        """All ids in catalogue order."""
        return list(self._claims)

    def attach(self, claim_id: str, fn: Check) -> Check:
        """Register ``fn`` as the check of ``claim_id``."""
        claim = self[claim_id]
        if claim.check is not None:
            raise ValueError(f"claim {claim_id!r} already has a check ({claim.check.__qualname__})")
        claim.check = fn
        return fn

    def order(self, ids: Iterable[str] | None = None) -> list[str]:
        """Topological order of ``ids`` (all by default) by declared dependencies, catalogue order within a level.

        Dependencies outside ``ids`` are ignored for ordering. Raises ``ValueError`` on a cycle.
        """
        chosen = self.ids() if ids is None else [self[i].id for i in dict.fromkeys(ids)]
        chosen_set = set(chosen)
        for cid in chosen:
            for dep in self[cid].depends:
                self[dep]  # unknown dependency ids are a catalogue error
        done: list[str] = []
        placed: set[str] = set()
        remaining = list(chosen)
        while remaining:
            ready = [c for c in remaining
                     if all(d in placed or d not in chosen_set for d in self[c].run_after)]
            if not ready:
                raise ValueError(f"dependency cycle among claims: {', '.join(remaining)}")
            for c in ready:
                done.append(c)
                placed.add(c)
            remaining = [c for c in remaining if c not in placed]
        return done


REGISTRY = Registry()


def key_figure(claim_id: str, name: str, unit: str = "") -> Callable[[Callable], Callable]:
    """Decorator: ``fn(evidence, params) -> float | None`` reads the key figure of ``claim_id`` (:class:`KeyFigure`)."""
    def deco(fn: Callable) -> Callable:
        claim = REGISTRY[claim_id]
        if claim.key_figure is not None:
            raise ValueError(f"claim {claim_id!r} already has a key figure ({claim.key_figure.name})")
        claim.key_figure = KeyFigure(name, unit, fn)
        return fn
    return deco


def check(claim_id: str) -> Callable[[Check], Check]:
    """Decorator: register the function as the check of ``claim_id`` in :data:`REGISTRY`."""
    def deco(fn: Check) -> Check:
        return REGISTRY.attach(claim_id, fn)
    return deco


def load_claims(registry: "Registry | None" = None) -> "Registry":
    """Import every module named under the entry-point group :data:`CLAIM_PLUGINS` (each registers its claims and
    checks in :data:`REGISTRY` when imported) and return the registry; importing twice is a no-op."""
    for ep in metadata.entry_points(group=CLAIM_PLUGINS):
        import_module(ep.value)
    return REGISTRY if registry is None else registry
