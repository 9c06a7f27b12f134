"""Claims, statuses and the registry that maps each catalogue id to its check.

A *claim* is one statement of the paper, keyed by its catalogue id (``CLAIMS.md``).
A *check* is a small function registered under that id: it receives a
:class:`Context` and returns an :class:`Outcome` holding one :class:`MethodResult`
per method that decided it, the evidence, the errata it found and the figures it drew.
The registry knows the claims' declared dependencies and orders them.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable

from .params import GameParameters

__all__ = [
    "Status", "MethodResult", "Outcome", "Claim", "Context", "HypothesisNotMet",
    "UnknownClaimError", "REGISTRY", "Registry", "check", "summarize",
]


class Status(str, enum.Enum):
    """The statuses of ``CLAIMS.md``, plus ``skipped``."""

    CERTIFIED = "certified"
    VERIFIED = "verified"
    REFUTED = "refuted"
    FAILED = "failed"
    ERROR = "error"
    SKIPPED = "skipped"

    def __str__(self) -> str:  # so f-strings and JSON show the plain word
        return self.value


class UnknownClaimError(KeyError):
    """An id that is not in the claim catalogue."""

    def __str__(self) -> str:
        return str(self.args[0])


class HypothesisNotMet(Exception):
    """Raised by a check whose hypotheses fail for the given parameters; the claim is ``skipped``."""


@dataclass(frozen=True)
class MethodResult:
    """One method's verdict on a claim (for example ``sympy-identity`` or ``dense-sampling``)."""

    name: str
    status: Status
    detail: str

    def to_dict(self) -> dict[str, str]:
        """JSON form."""
        return {"name": self.name, "status": str(self.status), "detail": self.detail}


@dataclass
class Outcome:
    """What a check returns.

    ``derivation`` is a list of ``{"label", "latex"}`` items typeset in the report;
    ``errata`` entries follow ``CLAIMS.md`` (``claim``, ``kind``, ``printed``, ``derived``, ``detail``);
    ``figures`` are paths relative to the figure directory.
    """

    methods: list[MethodResult] = field(default_factory=list)
    evidence: dict[str, Any] = field(default_factory=dict)
    errata: list[dict[str, Any]] = field(default_factory=list)
    figures: list[str] = field(default_factory=list)
    derivation: list[dict[str, str]] = field(default_factory=list)

    def method(self, name: str, status: Status | str, detail: str) -> MethodResult:
        """Record one method's verdict and return it."""
        result = MethodResult(name, Status(status), detail)
        self.methods.append(result)
        return result

    def derive(self, label: str, latex: str) -> None:
        """Add one typeset line of the derivation."""
        self.derivation.append({"label": label, "latex": latex})


@dataclass(frozen=True)
class Context:
    """What a check may use: the parameters, the run's depth, where figures go, and a seed.

    The depth is ``quick`` (small samples), the default, or ``thorough`` (larger samples);
    at most one of the two flags is set.
    """

    params: GameParameters
    quick: bool = False
    figure_dir: Path = Path("reports/figures")
    seed: int = 20261212
    jobs: int = 2          # worker processes a check may use inside itself (the run's --jobs)
    thorough: bool = False

    def __post_init__(self) -> None:
        if self.quick and self.thorough:
            raise ValueError("a run is either quick or thorough, not both")

    @property
    def depth(self) -> str:
        """``"quick"``, ``"default"`` or ``"thorough"``."""
        return "quick" if self.quick else "thorough" if self.thorough else "default"

    def samples(self, full: int, quick: int, thorough: int | None = None) -> int:
        """The sample count for this run depth; ``thorough`` defaults to ``full``."""
        if self.quick:
            return quick
        if self.thorough and thorough is not None:
            return thorough
        return full


Check = Callable[[Context], Outcome]


@dataclass
class Claim:
    """A catalogue entry: id, title, the paper's location and statement, dependencies, expectation.

    ``expected`` is the status the toolkit is expected to end with for the default
    parameters; ``expected_reason`` says why when it is not ``certified``/``verified``.
    ``requires_capture`` marks claims whose hypotheses include "the barrier does not close".
    ``pending`` names methods of the catalogue that no check implements yet (and the issue that will).
    ``certifying`` names the methods that prove the whole claim on their own (see :func:`summarize`).
    ``expected_at`` overrides ``expected`` at a run depth (``(("thorough", Status.REFUTED),)``): for a check whose
    default grids cannot decide what its finest ones do (see :meth:`expected_for`).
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
    requires_capture: bool = False
    pending: tuple[str, ...] = ()
    certifying: tuple[str, ...] = ()
    expected_at: tuple[tuple[str, Status], ...] = ()
    check: Check | None = None

    def expected_for(self, depth: str = "default") -> Status:
        """The expected status in a run of ``depth`` (``quick``, ``default``, ``thorough``)."""
        return dict(self.expected_at).get(depth, self.expected)

    def metadata(self) -> dict[str, Any]:
        """The parts of the claim that go into ``results.json`` beside its result."""
        return {"title": self.title, "location": self.location, "statement": self.statement,
                "section": self.section, "depends": list(self.depends),
                "planned_methods": list(self.methods), "pending": list(self.pending),
                "expected_reason": self.expected_reason,
                **({"expected_at": {d: str(st) for d, st in self.expected_at}} if self.expected_at else {})}


class Registry:
    """The ordered set of claims; ids are the public contract."""

    def __init__(self) -> None:
        self._claims: dict[str, Claim] = {}

    def add(self, claim: Claim) -> Claim:
        """Declare a claim; ids are unique."""
        if claim.id in self._claims:
            raise ValueError(f"claim {claim.id!r} declared twice")
        self._claims[claim.id] = claim
        return claim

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
                     if all(d in placed or d not in chosen_set for d in self[c].depends)]
            if not ready:
                raise ValueError(f"dependency cycle among claims: {', '.join(remaining)}")
            for c in ready:
                done.append(c)
                placed.add(c)
            remaining = [c for c in remaining if c not in placed]
        return done


REGISTRY = Registry()


def check(claim_id: str) -> Callable[[Check], Check]:
    """Decorator: register the function as the check of ``claim_id`` in :data:`REGISTRY`."""
    def deco(fn: Check) -> Check:
        return REGISTRY.attach(claim_id, fn)
    return deco


_SEVERITY = [Status.REFUTED, Status.ERROR, Status.FAILED]


def summarize(methods: Iterable[MethodResult], certifying: Iterable[str] = ()) -> Status:
    """The strongest honest summary of a claim's methods (``CLAIMS.md``, Statuses).

    One refuting method makes the claim ``refuted``; then ``error``, then ``failed``.
    Otherwise ``certified`` if every method that ran certified, or if the claim names
    ``certifying`` methods (those that prove the whole claim on their own) and all of them
    certified, the other methods being numerical cross-checks that agreed; ``verified`` if the
    methods that ran certified or verified; ``skipped`` if no method ran.
    """
    methods = list(methods)
    ran = [m.status for m in methods if m.status is not Status.SKIPPED]
    for bad in _SEVERITY:
        if bad in ran:
            return bad
    if not ran:
        return Status.SKIPPED
    if all(s is Status.CERTIFIED for s in ran):
        return Status.CERTIFIED
    cert = set(certifying)
    if cert and all(any(m.name == c and m.status is Status.CERTIFIED for m in methods) for c in cert):
        return Status.CERTIFIED
    return Status.VERIFIED
