"""The typed records of a run: a method's verdict, an erratum, a check's outcome and a claim's run record.

Each has one schema, used both when a record is written and when it is read back (from the cache or
``results.json``): ``to_dict`` writes the JSON form, ``from_dict`` reads and validates it, raising
:class:`RecordError`. Paper-neutral (``verify.core``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping

from verify.core.jsonable import jsonable
from verify.core.status import Status

__all__ = ["RecordError", "require", "MethodResult", "ERRATUM_KINDS", "Erratum", "Outcome", "RunRecord", "is_figure_entry"]


class RecordError(ValueError):
    """A record (method result, erratum, run record) that does not follow its schema."""


def require(ok: bool, what: str) -> None:
    """Raise :class:`RecordError` with ``what`` unless ``ok``: the one guard of every record's validation."""
    if not ok:
        raise RecordError(what)


def _keys(data: Any, what: str, required: Iterable[str], optional: Iterable[str] = (), extra: bool = False) -> None:
    """``data`` is a mapping with every ``required`` key and (unless ``extra``) no key beyond ``optional``."""
    require(isinstance(data, Mapping), f"{what}: expected an object, got {type(data).__name__}")
    missing = [k for k in required if k not in data]
    require(not missing, f"{what}: missing {', '.join(missing)}")
    if not extra:
        unknown = sorted(set(data) - set(required) - set(optional))
        require(not unknown, f"{what}: unknown field(s) {', '.join(map(str, unknown))}")


def _status(value: Any, what: str) -> Status:
    try:
        return Status(value)
    except ValueError:
        raise RecordError(f"{what}: unknown status {value!r} (one of {', '.join(str(s) for s in Status)})") from None


def _text(value: Any, what: str, optional: bool = False) -> None:
    require(isinstance(value, str) or (optional and value is None),
          f"{what}: expected a string{' or null' if optional else ''}, got {type(value).__name__}")


@dataclass(frozen=True)
class MethodResult:
    """One method's verdict on a claim (for example ``sympy-identity`` or ``dense-sampling``).

    The JSON form is ``{"name", "status", "detail"}`` and, for a method that decides on a finite sample (states,
    games, grid points), ``"samples"``: how many it judged. The name must be one the catalogue declares for the
    claim (the runner checks it); a ``verified`` or ``certified`` verdict over zero samples is none
    (:func:`verify.core.rules.empty_sample_problem`). Beside the count, ``"tolerance"`` (name -> the tolerance it
    judged with) and ``"coverage"`` (name -> what its sample spans, measured from the samples:
    :mod:`verify.core.coverage`), the figures the catalogue pins (:func:`verify.core.rules.bound_deviations`).
    """

    name: str
    status: Status
    detail: str
    samples: int | None = None
    tolerance: Mapping[str, float] | None = None
    coverage: Mapping[str, Any] | None = None

    def __post_init__(self) -> None:
        _text(self.name, "method name")
        object.__setattr__(self, "status", _status(self.status, f"method {self.name!r}"))
        _text(self.detail, f"method {self.name!r}: detail")
        require(self.samples is None or (isinstance(self.samples, int) and not isinstance(self.samples, bool)
                                         and self.samples >= 0),
                f"method {self.name!r}: samples must be a count >= 0 or absent, got {self.samples!r}")
        if self.tolerance is not None:
            require(isinstance(self.tolerance, Mapping) and all(
                isinstance(k, str) and isinstance(v, (int, float)) and not isinstance(v, bool) and v >= 0
                for k, v in self.tolerance.items()),
                f"method {self.name!r}: tolerance must map names to numbers >= 0, got {self.tolerance!r}")
            object.__setattr__(self, "tolerance", {k: float(v) for k, v in self.tolerance.items()})
        if self.coverage is not None:
            from verify.core.coverage import coverage_problem
            require(isinstance(self.coverage, Mapping) and all(isinstance(k, str) for k in self.coverage),
                    f"method {self.name!r}: coverage must map names to figures, got {self.coverage!r}")
            bad = {k: coverage_problem(v) for k, v in self.coverage.items() if coverage_problem(v)}
            require(not bad, f"method {self.name!r}: coverage {bad}")
            object.__setattr__(self, "coverage", {k: (list(v) if isinstance(v, tuple) else v)
                                                  for k, v in self.coverage.items()})

    def __hash__(self) -> int:
        return hash((self.name, self.status, self.detail, self.samples))

    def to_dict(self) -> dict[str, Any]:
        """JSON form."""
        out: dict[str, Any] = {"name": self.name, "status": str(self.status), "detail": self.detail}
        if self.samples is not None:
            out["samples"] = self.samples
        if self.tolerance is not None:
            out["tolerance"] = dict(self.tolerance)
        if self.coverage is not None:
            out["coverage"] = jsonable(dict(self.coverage))
        return out

    @classmethod
    def from_dict(cls, data: Any) -> "MethodResult":
        """Read and validate the JSON form; raises :class:`RecordError`."""
        _keys(data, "method", ("name", "status", "detail"), optional=("samples", "tolerance", "coverage"))
        return cls(data["name"], _status(data["status"], f"method {data['name']!r}"), data["detail"],
                   data.get("samples"), data.get("tolerance"), data.get("coverage"))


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
        :func:`verify.core.jsonable.jsonable`.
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
        require(isinstance(self.kind, str) and self.kind in ERRATUM_KINDS,
              f"erratum: kind {self.kind!r} is not one of {', '.join(ERRATUM_KINDS)} (CLAIMS.md)")
        for name in ("printed", "derived", "detail"):
            _text(getattr(self, name), f"erratum: {name}")
        for name in ("location", "claim", "printed_latex", "derived_latex"):
            _text(getattr(self, name), f"erratum: {name}", optional=True)
        require(isinstance(self.extra, Mapping) and all(isinstance(k, str) for k in self.extra),
              "erratum: extra must map names to values")
        clash = set(self.extra) & set(self.FIELDS)
        require(not clash, f"erratum: extra repeats the field(s) {', '.join(sorted(clash))}")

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

    def method(self, name: str, status: Status | str, detail: str, samples: int | None = None,
               tolerance: Mapping[str, float] | None = None, coverage: Mapping[str, Any] | None = None) -> MethodResult:
        """Record one method's verdict and return it; ``samples``: how many states, games or points a sampled method
        judged (a verdict over none is refused, :func:`verify.core.rules.empty_sample_problem`); ``tolerance`` and
        ``coverage``: the tolerances it judged with and what its sample spans, measured (:class:`MethodResult`)."""
        result = MethodResult(name, Status(status), detail, None if samples is None else int(samples),
                              None if tolerance is None else dict(tolerance), None if coverage is None else dict(coverage))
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


def is_figure_entry(f: Any) -> bool:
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
    ``skipped``; ``hypothesis_failed`` marks a skip because a required hypothesis's test says it fails for
    the parameters; ``hypothesis_recheck`` is the independent judgment of that hypothesis (``"holds"`` or
    ``"fails"``: its re-check, or at the reference parameters the catalogue's expectation; absent where there is
    none), and a skip it does not confirm is a deviation (see :func:`deviates`): ``"holds"`` beside
    ``hypothesis_failed`` (the test is wrong, or the catalogue), or ``"fails"`` without it (the test said it holds,
    the re-check that it fails: the claim is skipped, not run outside its hypothesis); ``error`` and ``traceback`` describe a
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
    hypothesis_recheck: str | None = None
    error: str | None = None
    traceback: str | None = None
    cached: bool | None = None

    #: the fields of the JSON form, in their order
    FIELDS = ("status", "expected", "methods", "evidence", "errata", "figures", "derivation", "skip_reason",
              "hypothesis_failed", "hypothesis_recheck", "error", "traceback", "seconds", "cached")

    #: the independent judgments of a hypothesis (:attr:`hypothesis_recheck`)
    RECHECKS = ("holds", "fails")

    def __post_init__(self) -> None:
        self.status = _status(self.status, "record")
        self.expected = _status(self.expected, "record: expected")
        self.validate()

    def validate(self) -> None:
        """Check every field's type and the fields' consistency; raises :class:`RecordError`."""
        require(isinstance(self.methods, list) and all(isinstance(m, MethodResult) for m in self.methods),
              "record: methods must be a list of MethodResult")
        require(isinstance(self.evidence, dict) and all(isinstance(k, str) for k in self.evidence),
              "record: evidence must be an object with string keys")
        require(isinstance(self.errata, list) and all(isinstance(e, Erratum) and e.claim is not None for e in self.errata),
              "record: errata must be a list of Erratum naming their claim")
        require(isinstance(self.figures, list) and all(is_figure_entry(f) for f in self.figures),
              "record: figures must be {file, caption} objects: a relative path inside the figure directory and a "
              "caption that says what the figure shows (not its file name)")
        require(isinstance(self.derivation, list) and all(
            isinstance(d, dict) and set(d) == {"label", "latex"} and all(isinstance(v, str) for v in d.values())
            for d in self.derivation), "record: derivation must be a list of {label, latex} strings")
        require(isinstance(self.seconds, (int, float)) and not isinstance(self.seconds, bool)
              and math.isfinite(self.seconds) and self.seconds >= 0, "record: seconds must be a finite number >= 0")
        for name in ("skip_reason", "error", "traceback"):
            _text(getattr(self, name), f"record: {name}", optional=True)
        require(isinstance(self.hypothesis_failed, bool), "record: hypothesis_failed must be a boolean")
        require(self.cached is None or isinstance(self.cached, bool), "record: cached must be a boolean")
        skipped, crashed = self.status is Status.SKIPPED, self.status is Status.ERROR
        require(skipped == (self.skip_reason is not None), "record: a skip_reason is given exactly when the status is skipped")
        require(crashed == (self.error is not None), "record: an error is given exactly when the status is error")
        require(not self.hypothesis_failed or skipped, "record: hypothesis_failed needs the status skipped")
        require(self.hypothesis_recheck is None or self.hypothesis_recheck in self.RECHECKS,
                f"record: hypothesis_recheck must be one of {', '.join(self.RECHECKS)} or absent, "
                f"got {self.hypothesis_recheck!r}")
        require(self.hypothesis_recheck is None or skipped, "record: hypothesis_recheck needs the status skipped")
        require(self.hypothesis_recheck != "holds" or self.hypothesis_failed,
                "record: hypothesis_recheck holds only beside hypothesis_failed (a skip the re-check contradicts)")
        require(self.traceback is None or crashed, "record: a traceback needs the status error")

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
        require(isinstance(data["methods"], list), "record: methods must be a list")
        require(isinstance(data["errata"], list), "record: errata must be a list")
        require("hypothesis_failed" not in data or data["hypothesis_failed"] is True,
              "record: hypothesis_failed is written only when true")
        fields = {k: data[k] for k in cls.FIELDS if k in data}
        fields["methods"] = [MethodResult.from_dict(m) for m in data["methods"]]
        fields["errata"] = [Erratum.from_dict(e) for e in data["errata"]]
        return cls(**fields)
