"""The typed parts of a claim's evidence that another layer reads: certificates, negative controls, power figures.

A check's evidence is a free-form ``dict`` (the report prints it as it is), except for the reserved keys other
layers read back:

* ``evidence["certificates"]``: a list of :class:`CertificateRecord` (a rigorous certificate or witness; the
  producer is :func:`verify.prover.record.certificate_record`), each with its :class:`NegativeControls`;
* ``evidence["power"]``: ``method -> `` :class:`PowerFigure` (the producer is the paper's ``record_power``).

Each has one schema: ``to_dict`` writes the JSON form, ``from_dict`` reads and validates it, raising
:class:`~verify.core.records.RecordError` naming the field. :class:`KeyFigureValue` is the number that sums up one
run of a claim for the atlas (:class:`verify.core.registry.KeyFigure`). Paper-neutral (``verify.core``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping

from verify.core.records import require
from verify.core.status import Verdict

__all__ = ["VERDICTS", "KINDS", "NegativeControls", "CertificateRecord", "PowerFigure", "KeyFigureValue",
           "certificates_of", "power_of", "RESERVED_EVIDENCE"]

#: the certificate verdicts, from the one status vocabulary (:class:`verify.core.status.Verdict`)
VERDICTS = tuple(str(v) for v in Verdict)
#: what a certificate is about: the run's point, a box of parameters, or a counterexample
KINDS = ("point", "parameter-box", "witness")
#: the evidence keys with a schema (everything else in the evidence is free-form)
RESERVED_EVIDENCE = ("certificates", "power")


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _pair(v: Any) -> bool:
    return isinstance(v, (list, tuple)) and len(v) == 2 and all(isinstance(x, str) for x in v)


def _covers_json(covers: Any) -> Any:
    def boxes(v):
        return [{k: (x if isinstance(x, str) else list(x)) for k, x in bx.items()} for bx in v]
    return {k: boxes(v) for k, v in covers.items()} if isinstance(covers, Mapping) else boxes(covers)


def _object(data: Any, what: str, required: tuple[str, ...] = ()) -> None:
    require(isinstance(data, Mapping), f"{what}: expected an object, got {type(data).__name__}")
    missing = [k for k in required if k not in data]
    require(not missing, f"{what}: missing {', '.join(missing)}")


@dataclass(frozen=True)
class NegativeControls:
    """The negative controls found in a proof's evidence (:func:`verify.prover.record.collect_controls`).

    Attributes
    ----------
    count : int
        How many controls.
    passed : bool
        Whether all of them passed (none certified what it must not).
    kinds : tuple of str
        Their kinds (``"branch-and-bound"``, ``"sos"``, the identity prover's names), sorted.
    margin : float or None
        The smallest certified margin, ``None`` when the proof has no branch-and-bound or SOS part.
    """

    count: int
    passed: bool
    kinds: tuple[str, ...] = ()
    margin: float | None = None

    FIELDS = ("count", "passed", "kinds", "margin")

    def __post_init__(self) -> None:
        require(isinstance(self.count, int) and not isinstance(self.count, bool) and self.count >= 0,
              f"negative_control: count must be an integer >= 0, got {self.count!r}")
        require(isinstance(self.passed, bool), f"negative_control: passed must be a boolean, got {self.passed!r}")
        require(isinstance(self.kinds, (list, tuple)) and all(isinstance(k, str) for k in self.kinds),
              "negative_control: kinds must be a list of strings")
        object.__setattr__(self, "kinds", tuple(self.kinds))
        require(self.margin is None or _number(self.margin),
              f"negative_control: margin must be a number or null, got {self.margin!r}")

    def to_dict(self) -> dict[str, Any]:
        """JSON form: ``{"count", "passed", "kinds", "margin"}``."""
        return {"count": self.count, "passed": self.passed, "kinds": list(self.kinds), "margin": self.margin}

    @classmethod
    def from_dict(cls, data: Any) -> "NegativeControls":
        """Read and validate the JSON form; raises :class:`~verify.core.records.RecordError`."""
        _object(data, "negative_control", cls.FIELDS)
        unknown = sorted(set(data) - set(cls.FIELDS))
        require(not unknown, f"negative_control: unknown field(s) {', '.join(map(str, unknown))}")
        return cls(data["count"], data["passed"], data["kinds"], data["margin"])

    @classmethod
    def collect(cls, proof: Any) -> "NegativeControls":
        """The controls nested anywhere in ``proof``: every ``negative_control`` entry (a branch-and-bound's, an SOS
        validation's) and ``negative_controls`` entry (the identity prover's), with the smallest certified margin
        (``margin`` of a control, ``min_lower_bound`` or ``min_G_lower_bound`` of an accepted branch-and-bound)."""
        found, margins, kinds = [], [], set()

        def walk(o: Any) -> None:
            if isinstance(o, Mapping):
                nc = o.get("negative_control")
                if isinstance(nc, Mapping):
                    found.append(bool(nc.get("passed")))
                    kinds.add("sos" if "touching" in nc and isinstance(nc.get("touching"), str) else "branch-and-bound")
                    try:
                        margins.append(float(nc["margin"]))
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
                        if _number(v):
                            margins.append(float(v))
                for v in o.values():
                    walk(v)
            elif isinstance(o, (list, tuple)):
                for v in o:
                    walk(v)
        walk(proof)
        return cls(len(found), all(found), tuple(sorted(kinds)), min(margins) if margins else None)


@dataclass(frozen=True)
class CertificateRecord:
    """One rigorous certificate or witness a check ran (``evidence["certificates"]``; :mod:`verify.prover.record`).

    Attributes
    ----------
    method : str
        The claim's method that reports it.
    kind : {"point", "parameter-box", "witness"}
        What the certificate is about (:data:`KINDS`).
    statement : str
        What is proven, in words.
    domain : mapping
        ``name -> [lo, hi]`` or ``name -> value``, as strings.
    verdict : {"proven", "refuted", "undecided"}
        The outcome (:data:`VERDICTS`).
    boxes : int
        Boxes examined by the branch-and-bound.
    seconds : float
        Wall time.
    witness : mapping or None
        The rigorous point where the statement fails, ``name -> value`` strings.
    negative_control : NegativeControls
        The proof's controls: a ``proven`` point or parameter-box certificate carries at least one, all passed.
    extra : mapping
        Anything else the check kept (enclosures, margins, a ``reason``): written after the named fields.
    needs : mapping or None
        The domain the statement needs, ``name -> [lo, hi]`` (exact rationals or Arb balls ``"[m +/- r]"``), computed
        by the producer independently of the certificate's set-up; a ``proven`` record whose proven domain does not
        contain it deviates (:data:`verify.core.rules.DOMAIN_RULE`). ``None``: not stated.
    covers : tuple of mapping, mapping or None
        The boxes the branch-and-bound proved, each ``name -> [lo, hi]`` (a union where the proof is piecewise;
        ``"any"`` for a variable the inequality does not involve), or ``part -> boxes`` for a certificate of several
        inequalities (each must cover ``needs``); ``None``: the proven domain is ``domain``.
    """

    method: str
    kind: str
    statement: str
    domain: Mapping[str, Any]
    verdict: str
    boxes: int = 0
    seconds: float = 0.0
    witness: Mapping[str, str] | None = None
    negative_control: NegativeControls = field(default_factory=lambda: NegativeControls(0, True))
    extra: Mapping[str, Any] = field(default_factory=dict)
    needs: Mapping[str, Any] | None = None
    covers: tuple[Mapping[str, Any], ...] | None = None

    FIELDS = ("method", "kind", "statement", "domain", "verdict", "boxes", "seconds", "witness", "negative_control")
    #: the optional named fields (written after :attr:`FIELDS` when stated)
    OPTIONAL = ("needs", "covers")

    def __post_init__(self) -> None:
        what = f"certificate of {self.method!r}"
        require(isinstance(self.method, str) and bool(self.method), f"certificate: method must be a non-empty string, "
              f"got {self.method!r}")
        require(self.kind in KINDS, f"{what}: kind must be one of {KINDS}, not {self.kind!r}")
        require(self.verdict in VERDICTS, f"{what}: verdict must be one of {VERDICTS}, not {self.verdict!r}")
        require(isinstance(self.statement, str), f"{what}: statement must be a string")
        require(isinstance(self.domain, Mapping) and all(
            isinstance(k, str) and (isinstance(v, str) or (isinstance(v, (list, tuple))
                                                           and all(isinstance(x, str) for x in v)))
            for k, v in self.domain.items()), f"{what}: domain must map names to a string or a list of strings")
        require(isinstance(self.boxes, int) and not isinstance(self.boxes, bool) and self.boxes >= 0,
              f"{what}: boxes must be an integer >= 0, got {self.boxes!r}")
        require(_number(self.seconds) and math.isfinite(self.seconds) and self.seconds >= 0,
              f"{what}: seconds must be a finite number >= 0, got {self.seconds!r}")
        require(self.witness is None or (isinstance(self.witness, Mapping) and all(
            isinstance(k, str) and isinstance(v, str) for k, v in self.witness.items())),
              f"{what}: witness must map names to strings, or be null")
        require(isinstance(self.negative_control, NegativeControls), f"{what}: negative_control must be NegativeControls")
        require(isinstance(self.extra, Mapping) and all(isinstance(k, str) for k in self.extra),
              f"{what}: extra must map names to values")
        require(self.needs is None or (isinstance(self.needs, Mapping) and all(
            isinstance(k, str) and _pair(v) for k, v in self.needs.items())),
              f"{what}: needs must map names to [lo, hi] string pairs, or be null")
        def boxes(v: Any) -> bool:
            return isinstance(v, (list, tuple)) and all(
                isinstance(bx, Mapping) and all(isinstance(k, str) and (isinstance(x, str) or _pair(x))
                                                for k, x in bx.items()) for bx in v)
        require(self.covers is None or boxes(self.covers) or (isinstance(self.covers, Mapping) and all(
            isinstance(k, str) and boxes(v) for k, v in self.covers.items())),
              f"{what}: covers must be a list of boxes mapping names to [lo, hi] string pairs (or part -> such a "
              f"list), or be null")
        if self.covers is not None and not isinstance(self.covers, Mapping):
            object.__setattr__(self, "covers", tuple(self.covers))
        clash = sorted(set(self.extra) & set(self.FIELDS + self.OPTIONAL))
        require(not clash, f"{what}: extra repeats the field(s) {', '.join(clash)}")
        nc = self.negative_control
        require(self.verdict != "proven" or self.kind == "witness" or (nc.count and nc.passed),
              f"certificate {self.statement[:80]!r} of {self.method!r}: a proven {self.kind} certificate must carry "
              f"its negative control (found {nc.count}, passed: {nc.passed})")

    @property
    def domain_text(self) -> str:
        """The domain in words: ``x in [lo, hi]; y = v``."""
        return "; ".join(f"{k} in [{', '.join(v)}]" if isinstance(v, (list, tuple)) else f"{k} = {v}"
                         for k, v in self.domain.items())

    def to_dict(self) -> dict[str, Any]:
        """JSON form: the named fields in :attr:`FIELDS` order, then ``extra``."""
        return {"method": self.method, "kind": self.kind, "statement": self.statement,
                "domain": {k: (list(v) if isinstance(v, (list, tuple)) else v) for k, v in self.domain.items()},
                "verdict": self.verdict, "boxes": self.boxes, "seconds": self.seconds,
                "witness": None if self.witness is None else dict(self.witness),
                "negative_control": self.negative_control.to_dict(),
                **({} if self.needs is None else {"needs": {k: list(v) for k, v in self.needs.items()}}),
                **({} if self.covers is None else {"covers": _covers_json(self.covers)}),
                **self.extra}

    @classmethod
    def from_dict(cls, data: Any) -> "CertificateRecord":
        """Read and validate the JSON form (fields beyond :attr:`FIELDS` and :attr:`OPTIONAL` go to ``extra``); raises
        :class:`~verify.core.records.RecordError`."""
        _object(data, "certificate", cls.FIELDS)
        fields = {k: data[k] for k in cls.FIELDS}
        fields["negative_control"] = NegativeControls.from_dict(data["negative_control"])
        return cls(**fields, needs=data.get("needs"), covers=data.get("covers"),
                   extra={k: v for k, v in data.items() if k not in cls.FIELDS + cls.OPTIONAL})


#: the keys of a power entry that are not a displacement
_POWER_META = ("samples", "seconds", "ladder", "meaning")


@dataclass(frozen=True)
class PowerFigure:
    """The power of one sampled method (``evidence["power"][method]``): the smallest displacement of each object it
    tests that its own sample detects.

    Attributes
    ----------
    method : str
        The sampled method.
    displacements : mapping
        ``object -> eps``: the smallest relative displacement detected, ``None`` when not even the ladder's top is.
        (Every numeric or null entry of the JSON form beyond ``samples`` and ``seconds``.)
    ladder : mapping
        The displacements tried (``lo``, ``hi``, ``per_decade``, ``refine``).
    samples : int or None
        The sample size.
    seconds : float or None
        Wall time.
    meaning : str or None
        What the displacement means, in words.
    extra : mapping
        The entry's other (non-numeric) fields.
    order : tuple of str
        The keys of the JSON form in their order (the report prints the evidence in it); empty: the natural order.
    """

    method: str
    displacements: Mapping[str, float | None]
    ladder: Mapping[str, Any]
    samples: Any = None
    seconds: float | None = None
    meaning: str | None = None
    extra: Mapping[str, Any] = field(default_factory=dict)
    order: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        what = f"power of {self.method!r}"
        require(isinstance(self.method, str) and bool(self.method), "power: method must be a non-empty string")
        require(isinstance(self.displacements, Mapping) and all(
            isinstance(k, str) and (v is None or _number(v)) for k, v in self.displacements.items()),
              f"{what}: displacements must map names to a number or null")
        require(isinstance(self.ladder, Mapping), f"{what}: ladder must be an object")
        require(_number(self.ladder.get("hi")), f"{what}: ladder: hi must be a number")
        require(self.seconds is None or _number(self.seconds), f"{what}: seconds must be a number")
        require(self.meaning is None or isinstance(self.meaning, str), f"{what}: meaning must be a string")
        require(isinstance(self.extra, Mapping) and not any(
            k in _POWER_META or v is None or _number(v) for k, v in self.extra.items()),
              f"{what}: extra holds only the non-numeric fields")
        clash = sorted(set(self.displacements) & set(_POWER_META))
        require(not clash, f"{what}: displacements repeat the field(s) {', '.join(clash)}")
        known = {*self.displacements, *_POWER_META, *self.extra}
        require(not self.order or (len(set(self.order)) == len(self.order) and set(self._keys()) <= set(self.order)
                                 <= known), f"{what}: order must name every key once")

    def _keys(self) -> list[str]:
        meta = [k for k, v in (("samples", self.samples), ("seconds", self.seconds), ("meaning", self.meaning))
                if v is not None]
        return [*self.displacements, *meta, *self.extra, "ladder"]

    def to_dict(self) -> dict[str, Any]:
        """JSON form: the displacements, ``samples``, ``seconds``, ``meaning``, the other fields, ``ladder`` (in
        :attr:`order` when given)."""
        values = {**self.displacements, "samples": self.samples, "seconds": self.seconds, "meaning": self.meaning,
                  **self.extra, "ladder": dict(self.ladder)}
        return {k: values[k] for k in (self.order or self._keys())}

    @classmethod
    def from_dict(cls, method: str, data: Any) -> "PowerFigure":
        """Read and validate the JSON form of ``method``'s entry; raises :class:`~verify.core.records.RecordError`."""
        _object(data, f"power of {method!r}", ("ladder",))
        displacements = {k: v for k, v in data.items() if k not in _POWER_META and (v is None or _number(v))}
        extra = {k: v for k, v in data.items() if k not in _POWER_META and k not in displacements}
        return cls(method, displacements, data["ladder"], samples=data.get("samples"), seconds=data.get("seconds"),
                   meaning=data.get("meaning"), extra=extra, order=tuple(data))


@dataclass(frozen=True)
class KeyFigureValue:
    """The number that sums up one run of a claim at one parameter point (:class:`verify.core.registry.KeyFigure`).

    Attributes
    ----------
    name : str
        What the number is, in the paper's terms.
    unit : str
        Its unit, ``""`` for a pure number.
    value : float or None
        The finite number, ``None`` where the run gives none.
    """

    name: str
    unit: str
    value: float | None

    def __post_init__(self) -> None:
        require(isinstance(self.name, str) and bool(self.name), "key figure: name must be a non-empty string")
        require(isinstance(self.unit, str), f"key figure {self.name!r}: unit must be a string")
        require(self.value is None or (_number(self.value) and math.isfinite(self.value)),
              f"key figure {self.name!r}: value must be a finite number or null, got {self.value!r}")

    def to_dict(self) -> dict[str, Any]:
        """JSON form: ``{"name", "unit", "value"}``."""
        return {"name": self.name, "unit": self.unit, "value": self.value}

    @classmethod
    def from_dict(cls, data: Any) -> "KeyFigureValue":
        """Read and validate the JSON form; raises :class:`~verify.core.records.RecordError`."""
        _object(data, "key figure", ("name", "unit", "value"))
        return cls(data["name"], data["unit"], data["value"])


def certificates_of(evidence: Mapping[str, Any]) -> tuple[CertificateRecord, ...]:
    """The typed certificate records of a claim's evidence (``evidence["certificates"]``, none when absent).

    Raises :class:`~verify.core.records.RecordError` when the entry is not a list of certificate records.
    """
    raw = evidence.get("certificates")
    if raw is None:
        return ()
    require(isinstance(raw, list), f"evidence: certificates must be a list, got {type(raw).__name__}")
    return tuple(CertificateRecord.from_dict(c) for c in raw)


def power_of(evidence: Mapping[str, Any]) -> tuple[PowerFigure, ...]:
    """The typed power figures of a claim's evidence (``evidence["power"]``, none when absent), in method order.

    Raises :class:`~verify.core.records.RecordError` when the entry is not ``method -> power figure``.
    """
    raw = evidence.get("power")
    if raw is None:
        return ()
    require(isinstance(raw, Mapping), f"evidence: power must be an object, got {type(raw).__name__}")
    return tuple(PowerFigure.from_dict(m, e) for m, e in raw.items())
