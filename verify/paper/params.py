"""The game parameters: one immutable, validated object (Section 3, Eqs. (3)-(4)).

Every number the toolkit uses about the robot, the evader and the scenario of
Theorem 1 comes from :class:`GameParameters`. Derived quantities (``rho_v``,
``rho_d``, ``S``, ``s_c``, ``y_c``, ...) are properties, so they can never go out
of step with the primary values.
"""
from __future__ import annotations

import math
import os
import stat
import tomllib
from dataclasses import asdict, dataclass, field, fields
from fractions import Fraction
from pathlib import Path
from typing import Any, Mapping

__all__ = ["GameParameters", "ParameterError", "DEFAULTS", "usable_part_angle", "switch_limit_angle", "barrier_closes",
           "CANONICAL_DIGITS", "DECIDABLE_GAP", "UNITS"]

#: significant digits of the dimensionless parameters the checks see (:meth:`GameParameters.canonical`): a relative
#: change below 5e-13, far inside every tolerance of the checks, that makes the same game in other units the same
#: input, bit for bit
CANONICAL_DIGITS = 12

#: the narrowest dimensionless gap the checks can decide: ``rho_v``, ``rho_d`` and ``Ve/Ve_max`` at least this, the
#: evader at least this much slower than the pursuer (``1 - rho_v``) and than ``Ve_max`` (``1 - Ve/Ve_max``), and the
#: start at least this far outside the disc and at most its inverse away (``|q1|/l - 1``, ``|q1|/l``). Closer to the
#: edges the checks' sampled grids (steps of 1e-3 l and up), integrator tolerances (1e-9 relative) and root
#: separations no longer resolve the game's scales, and a verdict there would be noise
DECIDABLE_GAP = 1e-6

#: the units of the canonical game (what the evidence, the figures and the times of a record are in)
UNITS = "lengths in units of l, speeds in units of Vp_max, times in units of l / Vp_max"


def usable_part_angle(rho_v: float) -> float:
    """``S = arccos(rho_v)`` (Sec. 4.2, Lemma 7): the one home of this formula for any evader speed."""
    return math.acos(rho_v)


def switch_limit_angle(rho_v: float, rho_d: float) -> float:
    """``s_c = arctan(rho_v rho_d)``: the last UP angle whose straight path reaches the y-axis (Lemma 8)."""
    return math.atan(rho_v * rho_d)


def barrier_closes(rho_v: float, rho_d: float) -> bool:
    """Lemma 7 / Theorem 4: the barrier meets the y-axis iff ``rho_v >= tan(S) / rho_d``."""
    return rho_v >= math.tan(usable_part_angle(rho_v)) / rho_d


class ParameterError(ValueError):
    """An invalid parameter value or parameter file; the message names the field and the allowed range."""


def _check_number(name: str, value: Any) -> float:
    """``value`` as a finite float, else a :class:`ParameterError` naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, float, Fraction)):
        raise ParameterError(f"{name}: expected a number, got {value!r} ({type(value).__name__})")
    try:
        as_float = float(value)
    except OverflowError:   # an int (or a Fraction) beyond the largest double: not inf, an exception
        as_float = math.inf
    if not math.isfinite(as_float):
        if isinstance(value, float):
            shown = repr(value)
        else:   # its order of magnitude, not its hundreds of digits (str() of a huge int even raises)
            v = Fraction(value)
            shown = f"about {'-' if v < 0 else ''}1e{math.floor(math.log10(abs(v.numerator)) - math.log10(v.denominator))}"
        raise ParameterError(f"{name}: must be finite, a number within double range (|{name}| <= 1.797e308), "
                             f"got {shown}")
    return as_float


@dataclass(frozen=True)
class GameParameters:
    """Parameters of the DDR-versus-omnidirectional-evader game.

    Parameters
    ----------
    l : float
        Capture distance (robot radius), ``l > 0``.
    b : float
        Distance from the robot centre to each wheel, ``0 < b <= l`` (Section 3, below Eq. (4)).
    Vp_max : float
        Maximum wheel (tangential) speed of the pursuer, ``Vp_max > 0``.
    Ve_max : float
        Maximum potential speed of the evader, ``0 < Ve_max < Vp_max`` (otherwise the
        usable part is empty: ``S = arccos(rho_v)`` needs ``rho_v < 1``).
    Ve : float
        The lower evader speed of Section 5, ``0 < Ve < Ve_max``.
    q1 : tuple of float
        Initial state of Theorem 1 in the reduced space, outside the capture disc.
    """

    l: float = 1.0
    b: float = 0.75
    Vp_max: float = 1.0
    Ve_max: float = 0.6
    Ve: float = 0.3
    q1: tuple[float, float] = field(default=(0.8363, 0.6261))

    def __post_init__(self) -> None:
        for name in ("l", "b", "Vp_max", "Ve_max", "Ve"):
            object.__setattr__(self, name, _check_number(name, getattr(self, name)))
        q1 = self.q1
        if isinstance(q1, (str, bytes, Mapping)) or not hasattr(q1, "__len__") or len(q1) != 2:
            raise ParameterError(f"q1: expected a pair [x, y], got {q1!r}")
        q1 = (_check_number("q1[0]", q1[0]), _check_number("q1[1]", q1[1]))
        object.__setattr__(self, "q1", q1)
        if self.l <= 0:
            raise ParameterError(f"l: capture distance must be > 0, got {self.l}")
        if self.b <= 0:
            raise ParameterError(f"b: wheel offset must be > 0, got {self.b}")
        if self.b > self.l:
            raise ParameterError(f"b: must satisfy b <= l (Eq. (4): l >= b), got b = {self.b} > l = {self.l}")
        if self.Vp_max <= 0:
            raise ParameterError(f"Vp_max: must be > 0, got {self.Vp_max}")
        if self.Ve_max <= 0:
            raise ParameterError(f"Ve_max: must be > 0, got {self.Ve_max}")
        if self.Ve_max >= self.Vp_max:
            raise ParameterError(
                f"Ve_max: must satisfy 0 < Ve_max < Vp_max (rho_v < 1, else the usable part is empty), "
                f"got Ve_max = {self.Ve_max} >= Vp_max = {self.Vp_max}")
        if not 0 < self.Ve < self.Ve_max:
            raise ParameterError(f"Ve: the lower evader speed must satisfy 0 < Ve < Ve_max = {self.Ve_max}, got {self.Ve}")
        if math.hypot(*q1) <= self.l:
            raise ParameterError(f"q1: the initial state must lie outside the capture disc |q1| > l = {self.l}, got {q1}")
        self._check_decidable()

    def _check_decidable(self) -> None:
        """Refuse ratios outside the range the checks decide (:data:`DECIDABLE_GAP`), naming the ratio and the range:
        in double precision any magnitude of ``l`` and ``Vp_max`` is fine (the checks see the ratios only,
        :meth:`canonical`), the ratios' distances to the edges of the game are not."""
        gap = DECIDABLE_GAP
        with_ratio = (("rho_d = b / l", self.b / self.l, gap, 1.0),
                      ("rho_v = Ve_max / Vp_max", self.Ve_max / self.Vp_max, gap, 1.0 - gap),
                      ("Ve / Ve_max", self.Ve / self.Ve_max, gap, 1.0 - gap),
                      ("|q1| / l", math.hypot(self.q1[0] / self.l, self.q1[1] / self.l), 1.0 + gap, 1.0 / gap))
        for name, value, lo, hi in with_ratio:
            if not lo <= value <= hi:
                short = name.split(" =")[0]
                raise ParameterError(f"{name} = {value:.6g}: the checks decide only {lo:.7g} <= {short} <= {hi:.7g} (closer "
                                     f"to the edge their grids and tolerances no longer resolve the game)")

    # ----- the dimensionless game ---------------------------------------------------------
    def canonical(self) -> "GameParameters":
        """The same game in units of ``l`` (lengths) and ``Vp_max`` (speeds): ``l = Vp_max = 1``, ``b = rho_d``,
        ``Ve_max = rho_v``, ``Ve = Ve / Vp_max`` and ``q1 / l``, each to :data:`CANONICAL_DIGITS` significant digits.

        Eqs. (1)-(4) are invariant under scaling lengths and speeds, so this is what every check sees (the runner
        hands the checks this form, :meth:`verify.core.Registry.set_canonical`): a verdict cannot depend on the
        units, and one game in any units is one input. The paper's own parameters are their own canonical form.

        Raises :class:`ParameterError` only where the rounding closes one of the strict inequalities (the
        constructor has already refused ratios outside the range the checks decide, :data:`DECIDABLE_GAP`).
        """
        def ratio(num: float, den: float) -> float:
            return float(f"{num / den:.{CANONICAL_DIGITS}g}")

        l, vp = self.l, self.Vp_max
        q1 = (ratio(self.q1[0], l), ratio(self.q1[1], l))
        rho_d, rho_v, ve = ratio(self.b, l), ratio(self.Ve_max, vp), ratio(self.Ve, vp)
        try:
            return GameParameters(l=1.0, b=rho_d, Vp_max=1.0, Ve_max=rho_v, Ve=ve, q1=q1)
        except ParameterError as exc:   # a strict inequality lost to the rounding
            raise ParameterError(f"in units of l and Vp_max ({CANONICAL_DIGITS} significant digits): {exc}") from None

    @property
    def is_canonical(self) -> bool:
        """Whether these are their own canonical form (:meth:`canonical`)."""
        return self.canonical() == self

    # ----- derived quantities -------------------------------------------------------------
    @property
    def rho_v(self) -> float:
        """Speed ratio ``Ve_max / Vp_max`` (Eq. (3))."""
        return self.Ve_max / self.Vp_max

    @property
    def rho_d(self) -> float:
        """Length ratio ``b / l`` (Eq. (4))."""
        return self.b / self.l

    @property
    def S(self) -> float:
        """Usable-part angle ``S = arccos(rho_v)`` (Section 4.2, Lemma 7)."""
        return usable_part_angle(self.rho_v)

    @property
    def s_c(self) -> float:
        """Last UP angle whose retro-time path reaches the y-axis, ``arctan(rho_v rho_d)`` (Lemma 8)."""
        return switch_limit_angle(self.rho_v, self.rho_d)

    @property
    def y_c(self) -> float:
        """Lower end of the universal surface, ``l / rho_v`` (Lemma 5)."""
        return self.l / self.rho_v

    @property
    def barrier_closes(self) -> bool:
        """True when ``rho_v >= tan(S) / rho_d`` (Lemma 7, Theorem 4): capture is not possible everywhere."""
        return barrier_closes(self.rho_v, self.rho_d)

    def exact(self) -> dict[str, Fraction]:
        """The primary values as exact rationals (from their shortest decimal representation)."""
        return {f.name: Fraction(repr(getattr(self, f.name)))
                for f in fields(self) if f.name != "q1"}

    def to_dict(self) -> dict[str, Any]:
        """Primary and derived values, JSON-ready."""
        d = asdict(self)
        d["q1"] = list(self.q1)
        d["derived"] = {k: getattr(self, k) for k in ("rho_v", "rho_d", "S", "s_c", "y_c", "barrier_closes")}
        return d

    # ----- construction -------------------------------------------------------------------
    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], source: str = "parameters") -> "GameParameters":
        """Build from a mapping (a parsed TOML table); unknown keys are rejected.

        The mapping may hold the fields at the top level or under a ``[game]`` table.
        """
        if not isinstance(data, Mapping):
            raise ParameterError(f"{source}: expected a table of parameters, got {type(data).__name__}")
        data = dict(data)
        if "game" in data:
            game = data.pop("game")
            if not isinstance(game, Mapping):
                raise ParameterError(f"{source}: [game] must be a table")
            if data:
                raise ParameterError(f"{source}: unknown top-level keys {sorted(data)} (allowed: [game])")
            data = dict(game)
        allowed = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - allowed)
        if unknown:
            raise ParameterError(f"{source}: unknown parameter(s) {unknown}; allowed: {sorted(allowed)}")
        try:
            return cls(**data)
        except ParameterError as exc:
            raise ParameterError(f"{source}: {exc}") from None

    @classmethod
    def from_toml(cls, path: str | Path) -> "GameParameters":
        """Load from a TOML file (see ``README.md`` for the format).

        The file must be a regular file of at most 1 MiB (a FIFO would block the run forever, a device could be
        endless) holding UTF-8 text without NUL bytes; a leading byte-order mark is ignored.
        """
        limit = 1 << 20   # a parameter file is a few lines
        path = Path(path)
        try:
            # O_NONBLOCK: opening a FIFO must not wait for a writer; the type is checked on the open file, not the name
            fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
        except OSError as exc:
            raise ParameterError(f"{path}: cannot read parameter file ({exc.strerror})") from None
        try:
            mode = os.fstat(fd).st_mode
            if not stat.S_ISREG(mode):
                kind = ("a directory" if stat.S_ISDIR(mode) else "a FIFO" if stat.S_ISFIFO(mode)
                        else "a device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else "a socket or other special file")
                raise ParameterError(f"{path}: not a regular file ({kind}); a parameter file is a regular TOML file")
            with os.fdopen(fd, "rb") as fh:
                fd = -1   # the file object closes it
                raw = fh.read(limit + 1)
        except OSError as exc:
            raise ParameterError(f"{path}: cannot read parameter file ({exc.strerror})") from None
        finally:
            if fd >= 0:
                os.close(fd)
        if len(raw) > limit:
            raise ParameterError(f"{path}: larger than 1 MiB; a parameter file is a few lines of TOML")
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise ParameterError(f"{path}: not UTF-8 text (byte {exc.start}: {exc.reason}); TOML files are UTF-8") from None
        nul = raw.find(b"\0")   # valid UTF-8, but tomllib would name it an odd character somewhere: say what it is
        if nul >= 0:
            raise ParameterError(f"{path}: NUL byte at offset {nul}; a parameter file is UTF-8 text")
        text = text.removeprefix("\ufeff")   # a byte-order mark, as some editors write: not part of the TOML
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ParameterError(f"{path}: malformed TOML ({exc})") from None
        except ValueError as exc:   # an integer of more digits than Python converts (its advice is not for a user)
            raise ParameterError(f"{path}: malformed TOML ({str(exc).split(';')[0]})") from None
        except RecursionError:
            raise ParameterError(f"{path}: malformed TOML (arrays or tables nested too deeply)") from None
        return cls.from_mapping(data, source=str(path))


DEFAULTS = GameParameters()
