"""A general rigorous prover by Arb ball arithmetic (python-flint): branch-and-bound and exact SOS validation.

Nothing here knows the paper; its certificates are in :mod:`verify.paper.certify.paper`.

:func:`prove_positive` proves ``f > 0`` on a box by recursive bisection with
``python-flint`` ``arb`` balls (rigorous enclosures, outward rounded). On every box
it takes the best of three rigorous lower bounds: the natural interval extension,
the monotonicity reduction (a coordinate in which the gradient enclosure has one
sign is replaced by the end point where ``f`` is smaller) and the mean-value form
``f(c) + sum_i grad_i(X) (X_i - c_i)``. A box whose lower bound is not positive is
bisected; a point where the enclosure of ``f`` is ``<= 0`` ends the search with a
witness.

:func:`sos_certificate` searches a Putinar certificate ``p = s0 + sum_i s_i g_i`` (``s_i``
sums of squares) with cvxpy + Clarabel, rounds it to rationals, makes the identity exact
and validates every Gram matrix by an exact rational LDL^T (:func:`_ldl_pivots`).

Box end points are exact rationals (``flint.fmpq``); bisection points are exact
midpoints, so the boxes tile the initial box exactly. Constants of a SymPy
expression are converted exactly (floats through their shortest decimal). The
functions must be real on the box: a square root is taken of the non-negative part
of its argument's enclosure (the caller makes sure square-root arguments are bounded
below by a positive constant on its boxes).
"""
from __future__ import annotations

import heapq
import itertools
import time
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Callable, Mapping, Sequence

import sympy as sp
from flint import arb, fmpq

__all__ = ["ArbFunction", "Certificate", "CertificateError", "NegativeControlError", "Number", "prove_positive", "interval", "to_fmpq",
           "enclosure", "dyadic_above", "sos_certificate"]

Number = int | float | Fraction | fmpq | str | sp.Rational


class CertificateError(ArithmeticError):
    """A step of a proof could not be carried out rigorously (for example a non-finite enclosure)."""


def to_fmpq(v: Number) -> fmpq:
    """An exact rational from an int, Fraction, SymPy rational, decimal string or float (shortest decimal)."""
    if isinstance(v, fmpq):
        return v
    if isinstance(v, float):
        v = Fraction(repr(float(v)))   # float() first: a NumPy float's repr is "np.float64(...)"
    elif isinstance(v, (str, sp.Basic)):
        v = Fraction(str(sp.Rational(str(v))))
    v = Fraction(v)
    return fmpq(v.numerator, v.denominator)


_q = to_fmpq


# ----- interval helpers (tight where plain ball arithmetic is not) ---------------------------------------
def interval(lo: Number, hi: Number) -> arb:
    """A ball containing the real interval ``[lo, hi]`` (exact rationals; outward rounded)."""
    a, b = _q(lo), _q(hi)
    if a > b:
        raise ValueError(f"empty interval [{a}, {b}]")
    return arb(a) if a == b else arb.union(arb(a), arb(b))


def _lohi(x: arb) -> tuple[arb, arb]:
    return x.lower(), x.upper()


def _mulpow(x: arb, n: int) -> arb:
    out = arb(1)
    for _ in range(n):
        out = out * x
    return out


def _ipow(x, n: int):
    """``x**n`` for an integer ``n`` with the exact range of the power on the ball (no dependency loss)."""
    if not isinstance(x, arb):
        x = arb(x)
    if n == 0:
        return arb(1)
    if n < 0:
        return 1 / _ipow(x, -n)
    if n == 1 or x.is_exact():
        return _mulpow(x, n)
    lo, hi = _lohi(x)
    if n % 2:
        return arb.union(_mulpow(lo, n), _mulpow(hi, n))
    if lo <= 0 <= hi:
        return arb.union(arb(0), _mulpow(max(-lo, hi), n))
    a, b = (lo, hi) if lo > 0 else (-hi, -lo)
    return arb.union(_mulpow(a, n), _mulpow(b, n))


def _isqrt(x):
    """Square root of the non-negative part of the ball (``nan`` if it is entirely negative)."""
    if not isinstance(x, arb):
        x = arb(x)
    lo, hi = _lohi(x)
    if hi < 0 or x.is_nan():
        return arb.nan()
    if x.is_exact():
        return x.sqrt()
    lo = lo if lo > 0 else arb(0)
    return arb.union(lo.sqrt(), hi.sqrt())


def _iabs(x):
    if not isinstance(x, arb):
        x = arb(x)
    lo, hi = _lohi(x)
    if lo >= 0:
        return x
    if hi <= 0:
        return -x
    return arb.union(arb(0), max(-lo, hi))


_FUNCS = {sp.sin: "sin", sp.cos: "cos", sp.tan: "tan", sp.atan: "atan", sp.asin: "asin", sp.acos: "acos",
          sp.exp: "exp", sp.log: "log"}


def _emit(e: sp.Expr, consts: dict) -> str:
    if e.is_Symbol:
        return e.name if e.name.isidentifier() else f"_v_{abs(hash(e.name))}"
    if e.is_Number or e is sp.pi:
        if e is sp.pi:
            key = "_pi"
            consts[key] = arb.pi()
            return key
        q = _q(sp.Rational(str(e)) if e.is_Float else e)
        key = f"_c{len(consts)}"
        consts[key] = arb(q)
        return key
    if e.is_Add:
        return "(" + " + ".join(_emit(a, consts) for a in e.args) + ")"
    if e.is_Mul:
        return "(" + " * ".join(_emit(a, consts) for a in e.args) + ")"
    if e.is_Pow:
        base, ex = e.args
        bs = _emit(base, consts)
        if ex.is_Integer:
            return f"_ipow({bs}, {int(ex)})"
        if ex.is_Rational and ex.q == 2:
            return f"_ipow(_isqrt({bs}), {int(ex.p)})"
        es = _emit(ex, consts)
        return f"(({bs}).log() * {es}).exp()"
    if isinstance(e, sp.Abs):
        return f"_iabs({_emit(e.args[0], consts)})"
    for fn, name in _FUNCS.items():
        if isinstance(e, fn):
            return f"_arb({_emit(e.args[0], consts)}).{name}()"
    raise NotImplementedError(f"no Arb translation for {type(e).__name__}: {e}")


def _compile(exprs: Sequence[sp.Expr], variables: Sequence[sp.Symbol]) -> Callable[..., tuple]:
    """Compile SymPy expressions to one Python function of ``arb`` arguments (common subexpressions shared)."""
    reps, reduced = sp.cse([sp.sympify(e) for e in exprs], symbols=sp.numbered_symbols("_t"))
    consts: dict = {}
    names = [v.name if v.name.isidentifier() else f"_v_{abs(hash(v.name))}" for v in variables]
    lines = [f"def _f({', '.join(names)}):"]
    for s_, ex in reps:
        lines.append(f"    {s_.name} = {_emit(ex, consts)}")
    lines.append("    return (" + ", ".join(_emit(ex, consts) for ex in reduced) + ",)")
    ns = {"_ipow": _ipow, "_isqrt": _isqrt, "_iabs": _iabs, "_arb": arb, **consts}
    exec("\n".join(lines), ns)  # noqa: S102 - generated from SymPy trees by _emit only
    return ns["_f"]


@dataclass
class ArbFunction:
    """A real function of named variables, evaluated on ``arb`` balls, with an optional gradient.

    Build from SymPy with :meth:`from_sympy` (value and gradient compiled together), or
    wrap any callables ``value(*balls) -> arb`` and ``gradient(*balls) -> list[arb]``
    that return rigorous enclosures.
    """

    variables: tuple[str, ...]
    value: Callable[..., arb]
    gradient: Callable[..., Sequence[arb]] | None = None
    expr: str = ""

    @classmethod
    def from_sympy(cls, expr: sp.Expr, variables: Sequence[sp.Symbol], gradient: bool = True) -> "ArbFunction":
        """Compile ``expr`` (and its partial derivatives in ``variables`` if ``gradient``) to ``arb`` evaluation.

        Parameters
        ----------
        expr : sympy.Expr
            The function; its free symbols must be among ``variables``.
        variables : sequence of sympy.Symbol
            The box coordinates, in order.
        gradient : bool
            Also compile the gradient (used for monotonicity and the mean-value form).
        """
        expr = sp.sympify(expr)
        extra = expr.free_symbols - set(variables)
        if extra:
            raise ValueError(f"free symbols not in the box: {sorted(map(str, extra))}")
        f0 = _compile([expr], variables)
        val = lambda *a: f0(*a)[0]  # noqa: E731
        grad = None
        if gradient:
            fg = _compile([sp.diff(expr, v) for v in variables], variables)
            grad = lambda *a: fg(*a)  # noqa: E731
        return cls(tuple(v.name for v in variables), val, grad, str(expr))


@dataclass
class Certificate:
    """The outcome of :func:`prove_positive`.

    ``verdict`` is ``True`` (``f > 0`` proven on the whole box), ``False`` (a point was
    found where the rigorous enclosure of ``f`` is ``<= 0``: ``witness`` and
    ``witness_value``) or ``None`` (budget exhausted; ``reason``). ``min_lower`` is the
    smallest lower bound over the accepted boxes (the certified margin), so ``f >= min_lower`` on the
    box when the verdict is ``True``; ``control`` then holds the negative controls that did not certify.
    """

    verdict: bool | None
    domain: dict[str, tuple[str, str]]
    boxes: int = 0
    max_depth: int = 0
    seconds: float = 0.0
    min_lower: float = float("inf")
    witness: dict[str, str] | None = None
    witness_value: str | None = None
    reason: str = ""
    options: dict = field(default_factory=dict)
    control: dict | None = None

    def to_evidence(self) -> dict:
        """JSON-serializable summary (for ``Outcome.evidence``)."""
        return {"verdict": self.verdict, "domain": {k: list(v) for k, v in self.domain.items()}, "boxes": self.boxes,
                "max_depth": self.max_depth, "seconds": round(self.seconds, 4),
                "min_lower_bound": None if self.min_lower == float("inf") else self.min_lower,
                "witness": self.witness, "witness_value": self.witness_value, "reason": self.reason,
                "options": self.options, **({"negative_control": self.control} if self.control else {})}


def _lower(x: arb) -> arb | None:
    if x.is_nan() or not x.is_finite():
        return None
    return x.lower()


NEEDLE = 16  # no coordinate is split once it is this many times narrower (relatively) than the widest free one


def _split_coordinate(lo, hi, red_lo, red_hi, w0, G) -> int | None:
    """The coordinate to bisect: largest ``|grad_i| w_i`` (or relative width without ``G``).

    Coordinates that monotonicity removed are skipped while others remain, and so are
    coordinates far narrower (relative to the initial box) than the widest candidate, so
    boxes do not become needles; the widest relative coordinate is the fallback.
    """
    n = len(lo)
    free = [i for i in range(n) if hi[i] != lo[i]]
    if not free:
        return None
    cand = [i for i in free if red_lo[i] != red_hi[i]] or free
    rel = {i: float((hi[i] - lo[i]) / w0[i]) for i in cand}
    relmax = max(rel.values())
    cand = [i for i in cand if rel[i] >= relmax / NEEDLE]
    if G is None:
        return max(cand, key=lambda i: rel[i])
    def score(i):
        g = G[i]
        if g.is_nan() or not g.is_finite():
            return float("inf")
        return float(_iabs(g).upper()) * float(hi[i] - lo[i]) + 1e-300 * rel[i]
    return max(cand, key=score)


def prove_positive(f: ArbFunction, box: Mapping[str, tuple[Number, Number]], *, max_boxes: int = 200_000,
                   max_depth: int = 200, derivative: bool = True, monotone: bool = True,
                   split: str = "influence", control: bool = True) -> Certificate:
    """Prove ``f > 0`` on a box by Arb branch-and-bound.

    Parameters
    ----------
    f : ArbFunction
        The function; its ``variables`` name the box coordinates.
    box : mapping
        ``variable -> (lo, hi)``, exact rationals or decimals (floats are taken at their
        shortest decimal). ``lo == hi`` fixes a coordinate.
    max_boxes, max_depth : int
        Budget: boxes examined and bisection depth.
    derivative : bool
        Use the gradient enclosure (mean-value form) where ``f`` has one.
    monotone : bool
        Use the gradient's sign to reduce a coordinate to one end point.
    split : {"influence", "width"}
        Bisect the coordinate with the largest ``|grad_i| * width_i`` or the largest
        width relative to the initial box.
    control : bool
        After a proof, run the negative controls (:func:`_negative_controls`): the same inequality shifted by its
        own margin, and a function touching zero; both must not certify (else :class:`NegativeControlError`).

    Returns
    -------
    Certificate
        ``verdict`` True / False (with a rigorous witness) / None (budget); ``control`` the negative controls.
    """
    names = f.variables
    if set(box) != set(names):
        raise ValueError(f"box variables {sorted(box)} differ from the function's {sorted(names)}")
    lo0 = [_q(box[n][0]) for n in names]
    hi0 = [_q(box[n][1]) for n in names]
    w0 = [h - lo for lo, h in zip(lo0, hi0)]
    if any(w < 0 for w in w0):
        raise ValueError("a box has lo > hi")
    use_grad = f.gradient is not None and (derivative or monotone)
    dom = {n: (str(a), str(b)) for n, a, b in zip(names, lo0, hi0)}
    cert = Certificate(None, dom, options={"derivative": derivative and f.gradient is not None,
                                           "monotone": monotone and f.gradient is not None, "split": split,
                                           "max_boxes": max_boxes, "max_depth": max_depth})
    t0 = time.perf_counter()
    tie = itertools.count()
    heap = [(float("-inf"), next(tie), lo0, hi0, 0)]
    min_lower = None
    tightest = None   # the point a negative control tests: the midpoint of the accepted box with the smallest bound
    while heap:
        _, _, lo, hi, depth = heapq.heappop(heap)
        cert.boxes += 1
        cert.max_depth = max(cert.max_depth, depth)
        if cert.boxes > max_boxes:
            cert.reason = f"budget of {max_boxes} boxes exhausted; {len(heap) + 1} boxes open"
            break
        X = [arb(a) if a == b else arb.union(arb(a), arb(b)) for a, b in zip(lo, hi)]
        lb = _lower(f.value(*X))
        G = None
        red_lo, red_hi = list(lo), list(hi)
        if use_grad:
            G = list(f.gradient(*X))
            if monotone:
                for i, g in enumerate(G):
                    if lo[i] == hi[i] or g.is_nan():
                        continue
                    if g > 0:
                        red_hi[i] = lo[i]
                    elif g < 0:
                        red_lo[i] = hi[i]
                if red_lo != lo or red_hi != hi:
                    Xr = [arb(a) if a == b else arb.union(arb(a), arb(b)) for a, b in zip(red_lo, red_hi)]
                    lr = _lower(f.value(*Xr))
                    if lr is not None and (lb is None or lr > lb):
                        lb = lr
            if derivative:
                c = [(a + b) / 2 for a, b in zip(red_lo, red_hi)]
                mv = f.value(*[arb(ci) for ci in c])
                for i, g in enumerate(G):
                    h = (red_hi[i] - red_lo[i]) / 2
                    if h:
                        mv = mv + g * arb(0, arb(h).upper())
                lm = _lower(mv)
                if lm is not None and (lb is None or lm > lb):
                    lb = lm
        if lb is not None and lb > 0:
            if min_lower is None or lb < min_lower:
                min_lower, tightest = lb, [(a + b) / 2 for a, b in zip(red_lo, red_hi)]
            continue
        # a candidate counterexample: the midpoint of the (reduced) box, evaluated rigorously
        c = [(a + b) / 2 for a, b in zip(red_lo, red_hi)]
        fc = f.value(*[arb(ci) for ci in c])
        if not fc.is_nan() and fc.upper() <= 0:
            cert.verdict = False
            cert.witness = {n: str(ci) for n, ci in zip(names, c)}
            cert.witness_value = fc.str(10, radius=True)
            cert.reason = "f <= 0 at the witness (rigorous enclosure)"
            break
        if depth >= max_depth:
            cert.reason = f"depth {max_depth} reached at {dict(zip(names, map(str, lo)))}"
            break
        # choose the coordinate to bisect
        best = _split_coordinate(lo, hi, red_lo, red_hi, w0, G if split == "influence" else None)
        if best is None:
            cert.reason = "a degenerate (point) box could not be decided"
            break
        mid = (lo[best] + hi[best]) / 2
        key = float(lb) if lb is not None else float("-inf")
        l1, h1 = list(lo), list(hi)
        h1[best] = mid
        l2, h2 = list(lo), list(hi)
        l2[best] = mid
        heapq.heappush(heap, (key, next(tie), l1, h1, depth + 1))
        heapq.heappush(heap, (key, next(tie), l2, h2, depth + 1))
    else:
        cert.verdict = True
        cert.reason = "f > 0 on every box of the tiling"
    cert.seconds = time.perf_counter() - t0
    if min_lower is not None:
        cert.min_lower = float(min_lower)
    if cert.verdict and control:
        cert.control = _negative_controls(f, box, cert, tightest, max_depth=max_depth, derivative=derivative,
                                          monotone=monotone, split=split)
    return cert


class NegativeControlError(RuntimeError):
    """A negative control certified: the prover accepted a statement that is false (or touches zero).

    Not a :class:`CertificateError` on purpose: no check may turn it into an undecided method. It propagates, and
    the runner records the claim as ``error``.
    """


_TOUCHING: dict = {}


def _touching_control(n: int, *, max_depth: int, derivative: bool, monotone: bool, split: str) -> dict:
    """The prover on functions that touch zero or are negative somewhere on ``[0, 1]^n``: no correct prover
    certifies them ``> 0``. ``sum_i (x_i - 1/3)^2`` is zero at a point no bisection reaches exactly (the boxes around
    it have lower bounds just below 0, which a prover accepting slightly negative bounds or an unsound mean-value form
    takes), ``sum_i x_i^2`` at a corner; ``sum_i x_i - 1/3`` and ``sum_i (1 - x_i) - 1/3`` are monotone and negative at
    one corner (a monotonicity reduction to the wrong end point takes them); ``13/10 + z - 3/5 z^2`` (``z = 2 x_1 - 1``)
    is ``-3/10`` at ``z = -1`` and its gradient enclosure straddles zero on the whole box, where the mean-value form is
    ``13/10 - 11/5 < 0`` but with half the radius ``13/10 - 11/10 > 0`` (an unsound form takes it). Memoized per
    dimension and options."""
    key = (n, max_depth, derivative, monotone, split)
    if key not in _TOUCHING:
        xs = sp.symbols(f"u0:{n}", real=True)   # not _c*: the compiled constants are named so
        runs = []
        for name, expr in ((f"sum (x_i - 1/3)^2 on [0, 1]^{n} (zero inside, at no bisection point)",
                            sum((x - sp.Rational(1, 3)) ** 2 for x in xs)),
                           (f"sum x_i^2 on [0, 1]^{n} (zero at a corner)", sum(x ** 2 for x in xs)),
                           (f"sum x_i - 1/3 on [0, 1]^{n} (increasing, negative at 0)", sum(xs) - sp.Rational(1, 3)),
                           (f"sum (1 - x_i) - 1/3 on [0, 1]^{n} (decreasing, negative at 1)",
                            sum(1 - x for x in xs) - sp.Rational(1, 3)),
                           (f"13/10 + z - 3/5 z^2, z = 2 x_1 - 1, on [0, 1]^{n} (negative at z = -1)",
                            sp.Rational(13, 10) + (2 * xs[0] - 1) - sp.Rational(3, 5) * (2 * xs[0] - 1) ** 2)):
            c = prove_positive(ArbFunction.from_sympy(expr, xs), {x.name: (0, 1) for x in xs}, max_boxes=2000,
                               max_depth=max_depth, derivative=derivative, monotone=monotone, split=split,
                               control=False)
            runs.append({"function": name, "verdict": c.verdict, "boxes": c.boxes, "reason": c.reason,
                         "seconds": c.seconds})
        _TOUCHING[key] = {"runs": runs, "verdict": True if any(r["verdict"] is True for r in runs) else None,
                          "seconds_once": round(sum(r["seconds"] for r in runs), 4)}
    return dict(_TOUCHING[key])


def _negative_controls(f: ArbFunction, box, cert: Certificate, point, **opts) -> dict:
    """Two runs that must not certify, after ``f > 0`` was proven (:func:`prove_positive` ``control``).

    *shifted*: ``f - (F + delta)``, with ``F`` the rigorous upper bound of ``f`` at the midpoint of the accepted box
    with the smallest lower bound (the certificate's tightest point) and ``delta = 2^-40 (1 + |F|)`` (above the
    rounding of the subtraction): the same inequality shifted by its own margin, false at that point. Same splits and
    order as the proof, budget twice its boxes. *touching*: :func:`_touching_control`. Raises
    :class:`NegativeControlError` if either certifies.
    """
    t0 = time.perf_counter()
    fc = f.value(*[arb(ci) for ci in point])
    if fc.is_nan() or not fc.is_finite():
        raise CertificateError("the negative control's point has no finite enclosure")
    F = fc.upper()
    shift = F + abs(F) * arb(2) ** -40 + arb(2) ** -40
    g = ArbFunction(f.variables, lambda *X: f.value(*X) - shift, f.gradient, f"({f.expr}) - {F.mid()}")
    c = prove_positive(g, box, max_boxes=2 * cert.boxes + 50, control=False, **opts)
    shifted = {"function": "f - (f(x_t) + delta), x_t the tightest box's midpoint (false at x_t)",
               "at": {n: str(v) for n, v in zip(f.variables, point)}, "shift": float(shift.mid()),
               "verdict": c.verdict, "boxes": c.boxes, "reason": c.reason}
    touching = _touching_control(len(f.variables), **opts)
    out = {"shifted": shifted, "touching": touching, "margin": cert.min_lower,
           "passed": shifted["verdict"] is not True and touching["verdict"] is not True,
           "seconds": round(time.perf_counter() - t0, 4)}
    if not out["passed"]:
        which = ", ".join(k for k in ("shifted", "touching") if out[k]["verdict"] is True)
        raise NegativeControlError(f"the prover's negative control ({which}) certified a false statement: "
                                   f"{shifted if shifted['verdict'] else touching}")
    return out


# ----- constants: enclosures and rational bounds -----------------------------------------------------
def enclosure(*exprs: sp.Expr) -> tuple[arb, ...]:
    """Arb enclosures of constant SymPy expressions (no free symbols), one per expression.

    Parameters
    ----------
    *exprs : sympy.Expr
        Constant expressions (numbers, ``pi``, the functions :func:`_emit` translates).

    Returns
    -------
    tuple of arb
        A ball containing each expression's value.
    """
    extra = set().union(*(sp.sympify(e).free_symbols for e in exprs)) if exprs else set()
    if extra:
        raise ValueError(f"not a constant: free symbols {sorted(map(str, extra))}")
    return _compile(list(exprs), [])()


def dyadic_above(x: arb, bits: int) -> fmpq:
    """The least multiple of ``2**-bits`` strictly above the upper end of the ball ``x``, checked rigorously.

    Parameters
    ----------
    x : arb
        A finite ball.
    bits : int
        Binary digits after the point (``bits >= 0``).

    Returns
    -------
    fmpq
        ``q = (floor(2**bits * upper(x)) + 1) / 2**bits``, so ``q > y`` for every ``y`` in ``x``.

    Raises
    ------
    CertificateError
        If ``x`` is not finite (``nan`` or an infinite radius) or ``q`` is not above its upper end (checked
        exactly, in rationals).
    """
    if bits < 0:
        raise ValueError(f"bits must be >= 0, not {bits}")
    if not isinstance(x, arb):
        x = arb(x)
    if x.is_nan() or not x.is_finite():
        raise CertificateError(f"no rational bound above a non-finite enclosure {x}")
    up = x.upper()
    if not up.is_exact():   # upper() is an exact point; anything else is not a bound we can round exactly
        raise CertificateError(f"the upper end of {x} is not exact")
    man, exp = (int(v) for v in up.man_exp())
    up_q = fmpq(man << exp) if exp >= 0 else fmpq(man, 1 << -exp)      # the upper end, as an exact rational
    shift = exp + bits
    n = man << shift if shift >= 0 else man >> -shift                  # floor(2**bits * upper), exactly
    q = fmpq(n + 1, 1 << bits)
    if not q > up_q:   # exact rational comparison (arb(q) could round q itself)
        raise CertificateError(f"the dyadic bound {q} is not above the upper end {up_q} of {x}")
    return q


# ----- exactly validated SOS (Putinar) certificates -------------------------------------------------
def _ldl_pivots(M: list[list[Fraction]]) -> list[Fraction]:
    """Pivots of the exact LDL^T factorization of a symmetric rational matrix (all > 0 iff positive definite)."""
    n = len(M)
    A = [row[:] for row in M]
    piv = []
    for k in range(n):
        p = A[k][k]
        piv.append(p)
        if p <= 0:
            return piv
        for i in range(k + 1, n):
            f = A[i][k] / p
            for j in range(k + 1, n):
                A[i][j] -= f * A[k][j]
    return piv


def sos_certificate(target: sp.Expr, constraints: Sequence[sp.Expr], variables: Sequence[sp.Symbol],
                    basis0: Sequence[sp.Expr], basis: Sequence[sp.Expr], *, denominator: int = 2**24,
                    margin0: float = 1e-3, margin: float = 1e-5) -> dict:
    """Find and exactly validate ``target = s0 + sum_i s_i g_i`` with ``s0, s_i`` sums of squares.

    ``s0 = m0^T Q0 m0`` over the monomials ``basis0`` and ``s_i = m^T Q_i m`` over ``basis``. The Gram
    matrices are found by an SDP (cvxpy + Clarabel, ``Q0 >= margin0 I``, ``Q_i >= margin I``), rounded to
    multiples of ``1/denominator``, the identity is made exact by the least-norm correction of ``Q0``
    (spread evenly over the entries of each monomial) and checked by exact expansion; every Gram matrix
    is then checked positive definite by an exact rational LDL^T. When ``validated``, ``target > 0``
    wherever every ``g_i >= 0`` (``target >= s0 >= lambda_min(Q0) |m0|^2 > 0``, ``basis0`` containing 1).

    Parameters
    ----------
    target : sympy.Expr
        The polynomial to prove positive; rational coefficients.
    constraints : sequence of sympy.Expr
        The ``g_i`` (rational polynomials), one multiplier each.
    variables : sequence of sympy.Symbol
        The polynomial variables.
    basis0 : sequence of sympy.Expr
        Monomials of ``s0`` (each a product of powers of ``variables`` with coefficient 1).
    basis : sequence of sympy.Expr
        Polynomials of the multipliers ``s_i``.
    denominator : int
        Rounding grid of the Gram matrices.
    margin0, margin : float
        Eigenvalue floors the SDP imposes on ``Q0`` and the ``Q_i`` (the exact check decides, not these).

    Returns
    -------
    dict
        ``validated`` (bool), ``solver_status``; after a solved SDP ``identity_residual`` (``"0"`` when exact),
        ``gram_s0_min_pivot``, ``gram_multiplier_min_pivots``; ``reason`` when not validated.
    """
    import cvxpy as cp   # lazily: CVXPY loads in seconds and only this SDP needs it
    import numpy as np   # lazily: only the SDP needs NumPy (the prover does not load it otherwise)
    xs = tuple(variables)
    B0, B1 = list(basis0), list(basis)
    n0, n1 = len(B0), len(B1)
    for m in B0:
        pm = sp.Poly(m, *xs)
        if len(pm.terms()) != 1 or pm.LC() != 1:
            raise ValueError(f"basis0 must consist of monomials with coefficient 1, not {m}")
    gs = list(constraints)
    Q0 = cp.Variable((n0, n0), PSD=True)
    Qs = [cp.Variable((n1, n1), PSD=True) for _ in gs]
    eqs: dict = {}
    for i, a in enumerate(B0):
        for j, c in enumerate(B0):
            m = sp.Poly(a * c, *xs).monoms()[0]
            eqs[m] = eqs.get(m, 0) + Q0[i, j]
    for g, Q in zip(gs, Qs):
        for i, a in enumerate(B1):
            for j, c in enumerate(B1):
                for m, cf in sp.Poly(sp.expand(a * c * g), *xs).terms():
                    eqs[m] = eqs.get(m, 0) + float(cf) * Q[i, j]
    T = dict(sp.Poly(target, *xs).terms())
    missing = set(T) - set(eqs)
    if any(T[m] != 0 for m in missing):
        return {"validated": False, "solver_status": None,
                "reason": "the target has monomials no multiplier or s0 can produce"}
    cons = [Q0 >> margin0 * np.eye(n0)] + [Q >> margin * np.eye(n1) for Q in Qs]
    cons += [e == float(T.get(m, 0)) for m, e in eqs.items()]
    prob = cp.Problem(cp.Minimize(0), cons)
    try:
        prob.solve(solver=cp.CLARABEL)
    except cp.SolverError as exc:  # pragma: no cover - solver failure is reported, not raised
        return {"validated": False, "solver_status": None, "reason": f"solver error: {exc}"}
    out = {"validated": False, "solver_status": prob.status}
    if prob.status not in ("optimal", "optimal_inaccurate"):
        out["reason"] = "the SDP found no certificate"
        return out

    def rnd(M):
        M = np.asarray(M)
        n = M.shape[0]
        return [[Fraction(round(float((M[i, j] + M[j, i]) / 2) * denominator), denominator) for j in range(n)]
                for i in range(n)]

    def sq(Q, B):
        return sum(sp.Rational(Q[i][j].numerator, Q[i][j].denominator) * B[i] * B[j]
                   for i in range(len(B)) for j in range(len(B)))
    Qr = [rnd(Q.value) for Q in Qs]
    rem = target
    for g, Q in zip(gs, Qr):
        rem -= sp.expand(sq(Q, B1) * g)
    rem = dict(sp.Poly(sp.expand(rem), *xs).terms())
    Q0r = rnd(Q0.value)
    classes: dict = {}
    for i, a in enumerate(B0):
        for j, c in enumerate(B0):
            classes.setdefault(sp.Poly(a * c, *xs).monoms()[0], []).append((i, j))
    extra = set(rem) - set(classes)
    if any(rem[m] != 0 for m in extra):
        out["reason"] = "the remainder has monomials outside s0's support"
        return out
    for m, cells in classes.items():
        want = Fraction(str(sp.Rational(rem.get(m, 0))))
        have = sum(Q0r[i][j] for i, j in cells)
        corr = (want - have) / len(cells)
        for i, j in cells:
            Q0r[i][j] += corr
    # the identity, exactly
    total = sq(Q0r, B0)
    for g, Q in zip(gs, Qr):
        total += sq(Q, B1) * g
    resid = sp.expand(total - target)
    sym = all(Q0r[i][j] == Q0r[j][i] for i in range(n0) for j in range(n0))
    piv0 = _ldl_pivots(Q0r)
    pivs = [_ldl_pivots(Q) for Q in Qr]
    ok = resid == 0 and sym and all(p > 0 for p in piv0) and all(p > 0 for ps in pivs for p in ps)
    out.update(validated=bool(ok), identity_residual=str(resid), gram_s0_min_pivot=str(min(piv0)),
               gram_multiplier_min_pivots=[str(min(ps)) for ps in pivs])
    if not ok:
        out["reason"] = ("the rounded identity is not exact" if resid != 0 else
                         "a Gram matrix is not symmetric" if not sym else "a Gram matrix is not positive definite")
    else:
        out["negative_control"] = _sos_controls(Q0r, sp.expand(total - target - sp.Rational(1, denominator)))
    return out


def _sos_controls(Q0: list[list[Fraction]], shifted_residual: sp.Expr) -> dict:
    """The negative controls of a validated SOS certificate (:func:`sos_certificate`); each must be rejected.

    *touching*: ``L D' L^T`` with ``Q0 = L D L^T`` (SymPy's exact LDL, independent of :func:`_ldl_pivots`) and the
    smallest ``D`` entry set to 0: positive semidefinite and singular, so not positive definite. *negative*: that entry
    set to ``-min D / 2``. *identity*: the target shifted by ``1/denominator`` leaves a non-zero exact residual. Raises
    :class:`NegativeControlError` if a control is accepted.
    """
    t0 = time.perf_counter()
    M = sp.Matrix([[sp.Rational(v.numerator, v.denominator) for v in row] for row in Q0])
    L, D = M.LDLdecomposition(hermitian=False)
    k = min(range(D.rows), key=lambda i: D[i, i])
    verdicts = {}
    for name, value in (("touching", sp.Integer(0)), ("negative", -D[k, k] / 2)):
        Dc = D.copy()
        Dc[k, k] = value
        C = L * Dc * L.T
        Cf = [[Fraction(int(sp.numer(C[i, j])), int(sp.denom(C[i, j]))) for j in range(C.cols)] for i in range(C.rows)]
        verdicts[name] = all(p > 0 for p in _ldl_pivots(Cf))   # True would be a wrong acceptance
    verdicts["identity"] = shifted_residual == 0
    out = {"touching": "L D L^T with its smallest pivot set to 0 (singular)", "negative": "that pivot set to -D_min/2",
           "identity": "the target shifted by 1/denominator", "accepted": sorted(k for k, v in verdicts.items() if v),
           "margin": str(D[k, k]), "passed": not any(verdicts.values()), "seconds": round(time.perf_counter() - t0, 4)}
    if not out["passed"]:
        raise NegativeControlError(f"the SOS validation's negative control(s) {out['accepted']} were accepted")
    return out
