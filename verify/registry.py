"""Claims, statuses and the registry that maps each catalogue id to its check.

A *claim* is one statement of the paper, keyed by its catalogue id (``CLAIMS.md``).
A *check* is a small function registered under that id: it receives a
:class:`Context` and returns an :class:`Outcome` holding one :class:`MethodResult`
per method that decided it, the evidence, the errata it found and the figures it drew.
The registry knows the claims' declared dependencies and orders them, the hypotheses
claims may require (registered by the catalogue, which knows the paper) and the paper's title.

The records a run produces are typed, with one schema each, used both when a record is
written and when it is read back from the cache: :class:`MethodResult`, :class:`Erratum`
and :class:`RunRecord` (``to_dict`` writes the JSON form, ``from_dict`` reads and validates it,
raising :class:`RecordError`).
"""
from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping

from ._jsonable import jsonable
from .params import GameParameters

__all__ = [
    "Status", "MethodResult", "Outcome", "Claim", "Context", "HypothesisNotMet",
    "UnknownClaimError", "REGISTRY", "Registry", "check", "summarize",
    "ERRATUM_KINDS", "Erratum", "RecordError", "RunRecord", "deviates", "method_deviations", "rule_self_test",
    "RuleSelfTestError", "STATUS_RULE", "ERRATUM_RULE",
    "REFUTING_KINDS", "erratum_rule_problems", "rule_violations", "KeyFigure", "key_figure",
]


class Status(str, enum.Enum):
    """The statuses of ``CLAIMS.md``, plus ``skipped``, each with its meaning and its colour.

    Each member is declared once, here, with everything the toolkit says about it:
    the word written to ``results.json``, the one-line meaning (after the Statuses
    section of ``CLAIMS.md``) and the colours the report and its dependency graph
    show it in. A member compares equal to its word (``Status.REFUTED ==
    "refuted"``), and ``Status("refuted")`` looks it up.

    Attributes
    ----------
    meaning : str
        What the status says about a claim, in one line.
    colour : str
        The fill colour, as an xcolor ``HTML`` hex code (``006400``).
    text_colour : str
        The xcolor name of the text colour readable on that fill (``white`` or ``black``).
    """

    CERTIFIED = ("certified", "exact symbolic identity, or a rigorous certificate over a stated domain",
                 "006400", "white")  # dark green
    VERIFIED = ("verified", "numerically confirmed; the sample count, domain and tolerance are recorded in "
                "the evidence", "5CB85C", "black")  # green
    REFUTED = ("refuted", "a counterexample was found", "D32F2F", "white")  # red
    FAILED = ("failed", "the check ran but could not decide the claim", "F0960F", "black")  # orange
    ERROR = ("error", "the check crashed; its message and traceback are recorded and the run goes on",
             "9C27B0", "white")  # purple
    SKIPPED = ("skipped", "not implemented yet, or the claim's hypotheses fail for these parameters",
               "C8C8C8", "black")  # grey

    def __new__(cls, value: str, meaning: str, colour: str, text_colour: str) -> "Status":
        """Create a member whose value is ``value`` and which carries its meaning and colours."""
        obj = str.__new__(cls, value)
        obj._value_ = value
        obj._meaning, obj._colour, obj._text_colour = meaning, colour, text_colour
        return obj

    @property
    def meaning(self) -> str:
        """What the status says about a claim, in one line (``CLAIMS.md``, Statuses)."""
        return self._meaning

    @property
    def colour(self) -> str:
        """The fill colour of the status in the report and the graph, an xcolor ``HTML`` hex code."""
        return self._colour

    @property
    def text_colour(self) -> str:
        """The xcolor name of the text colour on :attr:`colour` (``white`` or ``black``)."""
        return self._text_colour

    def __str__(self) -> str:  # so f-strings and JSON show the plain word
        return self.value


class UnknownClaimError(KeyError):
    """An id that is not in the claim catalogue."""

    def __str__(self) -> str:
        return str(self.args[0])


class HypothesisNotMet(Exception):
    """Raised by a check whose hypotheses fail for the given parameters; the claim is ``skipped``."""


class RecordError(ValueError):
    """A record (method result, erratum, run record) that does not follow its schema."""


def _need(ok: bool, what: str) -> None:
    if not ok:
        raise RecordError(what)


def _keys(data: Any, what: str, required: Iterable[str], optional: Iterable[str] = (), extra: bool = False) -> None:
    """``data`` is a mapping with every ``required`` key and (unless ``extra``) no key beyond ``optional``."""
    _need(isinstance(data, Mapping), f"{what}: expected an object, got {type(data).__name__}")
    missing = [k for k in required if k not in data]
    _need(not missing, f"{what}: missing {', '.join(missing)}")
    if not extra:
        unknown = sorted(set(data) - set(required) - set(optional))
        _need(not unknown, f"{what}: unknown field(s) {', '.join(map(str, unknown))}")


def _status(value: Any, what: str) -> Status:
    try:
        return Status(value)
    except ValueError:
        raise RecordError(f"{what}: unknown status {value!r} (one of {', '.join(str(s) for s in Status)})") from None


def _text(value: Any, what: str, optional: bool = False) -> None:
    _need(isinstance(value, str) or (optional and value is None),
          f"{what}: expected a string{' or null' if optional else ''}, got {type(value).__name__}")


@dataclass(frozen=True)
class MethodResult:
    """One method's verdict on a claim (for example ``sympy-identity`` or ``dense-sampling``).

    The JSON form is ``{"name", "status", "detail"}``; the name must be one the catalogue
    declares for the claim (the runner checks it).
    """

    name: str
    status: Status
    detail: str

    def __post_init__(self) -> None:
        _text(self.name, "method name")
        object.__setattr__(self, "status", _status(self.status, f"method {self.name!r}"))
        _text(self.detail, f"method {self.name!r}: detail")

    def to_dict(self) -> dict[str, str]:
        """JSON form."""
        return {"name": self.name, "status": str(self.status), "detail": self.detail}

    @classmethod
    def from_dict(cls, data: Any) -> "MethodResult":
        """Read and validate the JSON form; raises :class:`RecordError`."""
        _keys(data, "method", ("name", "status", "detail"))
        return cls(data["name"], _status(data["status"], f"method {data['name']!r}"), data["detail"])


#: the kinds of erratum (``CLAIMS.md``, Printed versus derived) and what each means
ERRATUM_KINDS: dict[str, str] = {
    "typo": "changes nothing once corrected",
    "notation": "a symbol or convention is used inconsistently; the mathematics is unaffected",
    "hypothesis": "an assumption is stronger, weaker or other than what the proof needs",
    "false": "changes a result of the paper",
}


@dataclass(frozen=True)
class Erratum:
    """A place where the paper's printed text differs from what the toolkit derives (``CLAIMS.md``).

    Parameters
    ----------
    kind : str
        One of :data:`ERRATUM_KINDS`.
    printed, derived : str
        What the paper prints and what holds, in plain text.
    detail : str
        Why, with the witness in words.
    location : str, optional
        Where in the paper.
    claim : str, optional
        The claim the erratum belongs to; the runner fills in the id of the check that found it.
    printed_latex, derived_latex : str, optional
        The two sides typeset, for the report.
    witness : object, optional
        A reproducible witness (point, parameters, values), JSON-serializable after
        :func:`verify._jsonable.jsonable`.
    extra : mapping, optional
        Further fields, written beside the others (kept so that nothing a check records is lost).
    """

    kind: str
    printed: str
    derived: str
    detail: str
    location: str | None = None
    claim: str | None = None
    printed_latex: str | None = None
    derived_latex: str | None = None
    witness: Any = None
    extra: Mapping[str, Any] = field(default_factory=dict)

    #: the named fields of the JSON form, in their order (``extra`` follows them)
    FIELDS = ("claim", "kind", "location", "printed", "derived", "printed_latex", "derived_latex", "detail",
              "witness")

    def __post_init__(self) -> None:
        _need(isinstance(self.kind, str) and self.kind in ERRATUM_KINDS,
              f"erratum: kind {self.kind!r} is not one of {', '.join(ERRATUM_KINDS)} (CLAIMS.md)")
        for name in ("printed", "derived", "detail"):
            _text(getattr(self, name), f"erratum: {name}")
        for name in ("location", "claim", "printed_latex", "derived_latex"):
            _text(getattr(self, name), f"erratum: {name}", optional=True)
        _need(isinstance(self.extra, Mapping) and all(isinstance(k, str) for k in self.extra),
              "erratum: extra must map names to values")
        clash = set(self.extra) & set(self.FIELDS)
        _need(not clash, f"erratum: extra repeats the field(s) {', '.join(sorted(clash))}")

    def to_dict(self) -> dict[str, Any]:
        """JSON form: the fields in the order of ``CLAIMS.md``, those left ``None`` omitted, then ``extra``."""
        out = {k: getattr(self, k) for k in self.FIELDS if getattr(self, k) is not None}
        out.update(self.extra)
        return jsonable(out)

    @classmethod
    def from_dict(cls, data: Any) -> "Erratum":
        """Read and validate the JSON form (unknown fields go to ``extra``); raises :class:`RecordError`."""
        _keys(data, "erratum", ("kind", "printed", "derived", "detail"), extra=True)
        known = {k: data[k] for k in cls.FIELDS if k in data}
        return cls(**known, extra={k: v for k, v in data.items() if k not in cls.FIELDS})

    def for_claim(self, claim_id: str) -> "Erratum":
        """This erratum, attributed to ``claim_id`` unless it names its claim already."""
        if self.claim is not None:
            return self
        return Erratum(**{k: getattr(self, k) for k in self.FIELDS if k != "claim"}, claim=claim_id,
                       extra=dict(self.extra))


@dataclass
class Outcome:
    """What a check returns.

    ``derivation`` is a list of ``{"label", "latex"}`` items typeset in the report;
    ``errata`` are :class:`Erratum` records (add them with :meth:`erratum`);
    ``figures`` are ``{"file", "caption"}`` entries (:meth:`Context.save_figure`), files relative to the figure
    directory. Every method name must be
    declared for the claim in the catalogue: the runner turns an undeclared one into ``error``.
    """

    methods: list[MethodResult] = field(default_factory=list)
    evidence: dict[str, Any] = field(default_factory=dict)
    errata: list[Erratum] = field(default_factory=list)
    figures: list[dict[str, str]] = field(default_factory=list)
    derivation: list[dict[str, str]] = field(default_factory=list)

    def method(self, name: str, status: Status | str, detail: str) -> MethodResult:
        """Record one method's verdict and return it."""
        result = MethodResult(name, Status(status), detail)
        self.methods.append(result)
        return result

    def derive(self, label: str, latex: str) -> None:
        """Add one typeset line of the derivation."""
        self.derivation.append({"label": label, "latex": latex})

    def erratum(self, kind: str, printed: str, derived: str, detail: str, **fields: Any) -> Erratum:
        """Record one erratum (the fields of :class:`Erratum`; unknown keywords go to its ``extra``) and return it."""
        known = {k: fields.pop(k) for k in list(fields) if k in Erratum.FIELDS}
        result = Erratum(kind=kind, printed=printed, derived=derived, detail=detail, **known, extra=fields)
        self.errata.append(result)
        return result


@dataclass(frozen=True)
class Context:
    """What a check may use: the parameters, the run's depth, where figures go, and a seed.

    The depth is ``quick`` (small samples), the default, or ``thorough`` (larger samples);
    at most one of the two flags is set. Checks choose by depth only through :meth:`samples`
    (counts) and :meth:`pick` (any value), never by testing the flags themselves, so every
    choice has its three values in one place. ``variants`` lets a check add parameter sets of its own to the given
    one (``partition-ocp`` and ``value-hji`` check two more by default); the claim atlas turns it off, so that a
    cell's verdict is about the cell's parameters alone.
    """

    params: GameParameters
    quick: bool = False
    figure_dir: Path = Path("reports/figures")
    seed: int = 20261212
    jobs: int = 2          # worker processes a check may use inside itself (the run's --jobs)
    thorough: bool = False
    variants: bool = True  # checks may add parameter sets of their own (False: the given point only, as in the atlas)

    def __post_init__(self) -> None:
        if self.quick and self.thorough:
            raise ValueError("a run is either quick or thorough, not both")

    @property
    def depth(self) -> str:
        """``"quick"``, ``"default"`` or ``"thorough"``."""
        return "quick" if self.quick else "thorough" if self.thorough else "default"

    def save_figure(self, fig: Any, name: str, caption: str) -> dict[str, str]:
        """Write ``fig`` as ``name.pdf`` and ``name.png`` into :attr:`figure_dir`, close it, and return the
        record's figure entry ``{"file": "name.pdf", "caption": caption}`` (for ``Outcome.figures``).

        The figure functions of :mod:`verify.figures` only draw; a check saves what they return here,
        under the name the report refers to. ``caption`` says what the figure shows, in plain text (the
        report typesets ``$...$`` as math); a file name is not a caption.
        """
        from .figures import save   # lazily: matplotlib is loaded only by checks that draw
        entry = {"file": save(fig, self.figure_dir, name), "caption": caption}
        _need(_is_figure(entry), f"figure {name!r}: the caption must say what the figure shows (got {caption!r})")
        return entry

    def samples(self, full: int, quick: int, thorough: int | None = None) -> int:
        """The sample count for this run depth; ``thorough`` defaults to ``full``."""
        return self.pick(full, quick=quick, thorough=thorough)

    def pick(self, default: Any, *, quick: Any = None, thorough: Any = None) -> Any:
        """Any value chosen by run depth (grid sizes, lists of levels, flags): the one mechanism checks use.

        Parameters
        ----------
        default : object
            The value at the default depth.
        quick, thorough : object, optional
            The values under ``--quick`` and ``--thorough``; each falls back to ``default`` when ``None``.

        Returns
        -------
        object
            ``quick`` in a quick run, ``thorough`` in a thorough one, else ``default`` (``None`` falls back).
        """
        if self.quick and quick is not None:
            return quick
        if self.thorough and thorough is not None:
            return thorough
        return default


Check = Callable[[Context], Outcome]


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
    read: Callable[[Mapping[str, Any], GameParameters], "float | None"]

    def value(self, evidence: Mapping[str, Any], params: GameParameters) -> float | None:
        """The number for one run, ``None`` if the evidence has none (a reader that fails says so by raising)."""
        if not evidence:
            return None
        v = self.read(evidence, params)
        if v is None:
            return None
        v = float(v)
        return v if math.isfinite(v) else None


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
    general: bool = False   # stated for general parameters: the claim atlas maps it over (rho_v, rho_d)
    key_figure: KeyFigure | None = None
    expected_methods: tuple[tuple[str, Status], ...] = ()
    expected_methods_at: tuple[tuple[str, str, Status], ...] = ()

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

    def metadata(self) -> dict[str, Any]:
        """The parts of the claim that go into ``results.json`` beside its result."""
        return {"title": self.title, "location": self.location, "statement": self.statement,
                "section": self.section, "depends": list(self.depends),
                "planned_methods": list(self.methods), "pending": list(self.pending),
                "expected_reason": self.expected_reason,
                **({"expected_at": {d: str(st) for d, st in self.expected_at}} if self.expected_at else {}),
                **({"corrects": self.corrects} if self.corrects else {})}


Hypothesis = Callable[[GameParameters], "str | None"]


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
        self.paper = paper

    def add(self, claim: Claim) -> Claim:
        """Declare a claim; ids are unique, ``certifying`` and ``pending`` name declared methods."""
        if claim.id in self._claims:
            raise ValueError(f"claim {claim.id!r} declared twice")
        if len(set(claim.methods)) != len(claim.methods):
            raise ValueError(f"claim {claim.id!r} declares a method twice: {', '.join(claim.methods)}")
        pinned = [n for n, _ in claim.expected_methods] + [n for _, n, _ in claim.expected_methods_at]
        for role, names in (("certifying", claim.certifying), ("pending", claim.pending),
                            ("expected_methods", pinned)):
            stray = claim.undeclared(names)
            if stray:
                raise ValueError(f"claim {claim.id!r}: {role} names undeclared method(s) {', '.join(map(repr, stray))} "
                                 f"(declared: {', '.join(claim.methods) or 'none'})")
        if claim.corrects is not None:
            if claim.id != f"{claim.corrects}-corrected":
                raise ValueError(f"claim {claim.id!r} corrects {claim.corrects!r}: its id must be {claim.corrects}-corrected")
            if claim.corrects not in self._claims:
                raise ValueError(f"claim {claim.id!r} corrects {claim.corrects!r}, which is not declared before it")
        self._claims[claim.id] = claim
        return claim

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

    def hypothesis(self, name: str, test: Hypothesis) -> Hypothesis:
        """Register the hypothesis ``name``: ``test(params)`` returns ``None`` if it holds, else the reason it fails."""
        if name in self._hypotheses:
            raise ValueError(f"hypothesis {name!r} registered twice")
        self._hypotheses[name] = test
        return test

    def hypotheses(self) -> list[str]:
        """The names of the registered hypotheses."""
        return list(self._hypotheses)

    def unmet(self, claim: Claim, params: GameParameters) -> str | None:
        """The reason the first of ``claim.requires`` that fails for ``params`` does, or ``None`` if all hold.

        Raises ``KeyError`` for a hypothesis nobody registered (a catalogue error).
        """
        for name in claim.requires:
            try:
                test = self._hypotheses[name]
            except KeyError:
                raise KeyError(f"claim {claim.id!r} requires the hypothesis {name!r}, which is not registered "
                               f"(registered: {', '.join(self._hypotheses) or 'none'})") from None
            reason = test(params)
            if reason:
                return reason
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


def _is_figure(f: Any) -> bool:
    """Whether ``f`` is a figure entry of a record: ``{"file": relative path, "caption": sentence}``."""
    if not (isinstance(f, dict) and set(f) == {"file", "caption"}):
        return False
    file, caption = f["file"], f["caption"]
    return (isinstance(file, str) and bool(file) and not Path(file).is_absolute() and ".." not in Path(file).parts
            and isinstance(caption, str) and bool(caption.strip()) and caption.strip() not in (file, Path(file).stem))


@dataclass
class RunRecord:
    """What one claim's run produced: the record ``results.json`` holds per claim (beside the claim's metadata).

    The one schema of a run record, used when the runner writes one and when it reads one back
    from the cache (:meth:`from_dict`). ``skip_reason`` is set exactly when the claim is
    ``skipped``; ``hypothesis_failed`` marks a skip because a required hypothesis fails for the
    parameters (not a deviation, see :func:`deviates`); ``error`` and ``traceback`` describe a
    crash (``error`` is set exactly when the status is ``error``); ``cached`` says whether the
    record was read from the cache. Fields left ``None`` (or ``hypothesis_failed`` left false)
    are omitted from the JSON form.
    """

    status: Status
    expected: Status
    methods: list[MethodResult] = field(default_factory=list)
    evidence: dict[str, Any] = field(default_factory=dict)
    errata: list[Erratum] = field(default_factory=list)
    figures: list[dict[str, str]] = field(default_factory=list)
    derivation: list[dict[str, str]] = field(default_factory=list)
    seconds: float = 0.0
    skip_reason: str | None = None
    hypothesis_failed: bool = False
    error: str | None = None
    traceback: str | None = None
    cached: bool | None = None

    #: the fields of the JSON form, in their order
    FIELDS = ("status", "expected", "methods", "evidence", "errata", "figures", "derivation", "skip_reason",
              "hypothesis_failed", "error", "traceback", "seconds", "cached")

    def __post_init__(self) -> None:
        self.status = _status(self.status, "record")
        self.expected = _status(self.expected, "record: expected")
        self.validate()

    def validate(self) -> None:
        """Check every field's type and the fields' consistency; raises :class:`RecordError`."""
        _need(isinstance(self.methods, list) and all(isinstance(m, MethodResult) for m in self.methods),
              "record: methods must be a list of MethodResult")
        _need(isinstance(self.evidence, dict) and all(isinstance(k, str) for k in self.evidence),
              "record: evidence must be an object with string keys")
        _need(isinstance(self.errata, list) and all(isinstance(e, Erratum) and e.claim is not None for e in self.errata),
              "record: errata must be a list of Erratum naming their claim")
        _need(isinstance(self.figures, list) and all(_is_figure(f) for f in self.figures),
              "record: figures must be {file, caption} objects: a relative path inside the figure directory and a "
              "caption that says what the figure shows (not its file name)")
        _need(isinstance(self.derivation, list) and all(
            isinstance(d, dict) and set(d) == {"label", "latex"} and all(isinstance(v, str) for v in d.values())
            for d in self.derivation), "record: derivation must be a list of {label, latex} strings")
        _need(isinstance(self.seconds, (int, float)) and not isinstance(self.seconds, bool)
              and math.isfinite(self.seconds) and self.seconds >= 0, "record: seconds must be a finite number >= 0")
        for name in ("skip_reason", "error", "traceback"):
            _text(getattr(self, name), f"record: {name}", optional=True)
        _need(isinstance(self.hypothesis_failed, bool), "record: hypothesis_failed must be a boolean")
        _need(self.cached is None or isinstance(self.cached, bool), "record: cached must be a boolean")
        skipped, crashed = self.status is Status.SKIPPED, self.status is Status.ERROR
        _need(skipped == (self.skip_reason is not None), "record: a skip_reason is given exactly when the status is skipped")
        _need(crashed == (self.error is not None), "record: an error is given exactly when the status is error")
        _need(not self.hypothesis_failed or skipped, "record: hypothesis_failed needs the status skipped")
        _need(self.traceback is None or crashed, "record: a traceback needs the status error")

    def to_dict(self) -> dict[str, Any]:
        """JSON form (the field order of the class; ``None`` and a false ``hypothesis_failed`` omitted)."""
        out: dict[str, Any] = {}
        for name in self.FIELDS:
            value = getattr(self, name)
            if value is None or (name == "hypothesis_failed" and not value):
                continue
            if name in ("status", "expected"):
                value = str(value)
            elif name in ("methods", "errata"):
                value = [v.to_dict() for v in value]
            elif name in ("figures", "derivation"):
                value = [dict(v) if isinstance(v, dict) else v for v in value]
            out[name] = value
        return out

    @classmethod
    def from_dict(cls, data: Any) -> "RunRecord":
        """Read and validate the JSON form; raises :class:`RecordError` on anything outside the schema."""
        required = ("status", "expected", "methods", "evidence", "errata", "figures", "derivation", "seconds")
        _keys(data, "record", required, cls.FIELDS)
        _need(isinstance(data["methods"], list), "record: methods must be a list")
        _need(isinstance(data["errata"], list), "record: errata must be a list")
        _need("hypothesis_failed" not in data or data["hypothesis_failed"] is True,
              "record: hypothesis_failed is written only when true")
        fields = {k: data[k] for k in cls.FIELDS if k in data}
        fields["methods"] = [MethodResult.from_dict(m) for m in data["methods"]]
        fields["errata"] = [Erratum.from_dict(e) for e in data["errata"]]
        return cls(**fields)


def method_deviations(record: Mapping[str, Any]) -> list[tuple[str, str, str]]:
    """The methods of a claim's record (``results.json``) that ended otherwise than pinned in ``expected_methods``.

    ``(name, status, expected)`` triples, in the pinned order; a pinned method the record does not report counts as
    ``skipped``. None for a claim skipped because a hypothesis fails for the parameters (no method ran, correctly).
    """
    if record.get("hypothesis_failed"):
        return []
    ran = {m.get("name"): m.get("status") for m in record.get("methods") or () if isinstance(m, Mapping)}
    return [(name, ran.get(name, "skipped"), exp) for name, exp in (record.get("expected_methods") or {}).items()
            if ran.get(name, "skipped") != exp]


def deviates(record: Mapping[str, Any]) -> bool:
    """Whether a claim's record (``results.json``) ended otherwise than the catalogue expects.

    The one rule, for the runner's exit code, the command line's table and the report: the
    status differs from ``expected``, or a method's status differs from its pinned
    ``expected_methods`` entry (:func:`method_deviations`), and the claim was not skipped because
    one of its hypotheses fails for the parameters (that is a correct answer, not a deviation).
    """
    if record.get("hypothesis_failed"):
        return False
    return record.get("status") != record.get("expected") or bool(method_deviations(record))


class RuleSelfTestError(AssertionError):
    """:func:`rule_self_test` found the status or deviation rule giving a wrong answer on a known case."""


def rule_self_test() -> None:
    """The negative and positive controls of the registry's own rules: :func:`summarize`, :func:`deviates` and
    :func:`method_deviations` on known cases (each a line of :data:`STATUS_RULE`). The runner calls it before a run;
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
    wrong = [f"case {i}: {got} (expected {want})" for i, (got, want) in enumerate(cases) if got is not want]
    rec = {"status": "refuted", "expected": "refuted", "expected_methods": {"a": "verified", "b": "refuted"},
           "methods": [{"name": "a", "status": "verified"}, {"name": "b", "status": "refuted"}]}
    bad = {**rec, "methods": [{"name": "a", "status": "failed"}, {"name": "b", "status": "refuted"}]}
    checks = [(deviates(rec), False), (deviates(bad), True), (method_deviations(bad), [("a", "failed", "verified")]),
              (deviates({"status": "failed", "expected": "certified"}), True),
              (deviates({"status": "skipped", "expected": "certified", "hypothesis_failed": True}), False)]
    wrong += [f"deviation case {i}: {got!r} (expected {want!r})" for i, (got, want) in enumerate(checks) if got != want]
    if wrong:
        raise RuleSelfTestError("the registry's status or deviation rule is broken: " + "; ".join(wrong))

