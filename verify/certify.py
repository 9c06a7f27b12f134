"""Rigorous certificates by Arb ball arithmetic: a generic branch-and-bound and the Section 6 uses of it.

:func:`prove_positive` proves ``f > 0`` on a box by recursive bisection with
``python-flint`` ``arb`` balls (rigorous enclosures, outward rounded). On every box
it takes the best of three rigorous lower bounds: the natural interval extension,
the monotonicity reduction (a coordinate in which the gradient enclosure has one
sign is replaced by the end point where ``f`` is smaller) and the mean-value form
``f(c) + sum_i grad_i(X) (X_i - c_i)``. A box whose lower bound is not positive is
bisected; a point where the enclosure of ``f`` is ``<= 0`` ends the search with a
witness.

Two uses (Sec. 6, Appendix A):

* :func:`lemma3_certificate`: ``dg/dr > 0`` (Lemma 3) on boxes of ``(r, xi, psi, z0)``
  that contain the printed mirror table's image of realistic mirror sizes and heights
  (:func:`mirror_domain`), with the full derivative and with its derived factors.
* :func:`observation_6_2_certificate`: Observation 6.2 (2d) at given game parameters,
  ``F(r, phi) < 0`` (Eq. (A.2)) on the closed box ``[0, phi_hi] x [0, l]`` with
  ``phi_hi >= phi_TS`` rigorous, so no root of ``F_phi`` lies in ``(0, l]``.

Box end points are exact rationals (``flint.fmpq``); bisection points are exact
midpoints, so the boxes tile the initial box exactly. Constants of a SymPy
expression are converted exactly (floats through their shortest decimal). The
functions must be real on the box: a square root is taken of the non-negative part
of its argument's enclosure (all square roots used here have arguments bounded
below by a positive constant on the boxes).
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

__all__ = ["ArbFunction", "Certificate", "prove_positive", "interval", "mirror_domain", "lemma3_functions",
           "lemma3_certificate", "observation_6_2_certificate", "observation_6_2_sos"]

Number = int | float | Fraction | fmpq | str | sp.Rational


def _q(v: Number) -> fmpq:
    """An exact rational from an int, Fraction, SymPy rational, decimal string or float (shortest decimal)."""
    if isinstance(v, fmpq):
        return v
    if isinstance(v, float):
        v = Fraction(repr(v))
    elif isinstance(v, (str, sp.Basic)):
        v = Fraction(str(sp.Rational(str(v))))
    v = Fraction(v)
    return fmpq(v.numerator, v.denominator)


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
    smallest lower bound over the accepted boxes, so ``f >= min_lower`` on the box when
    the verdict is ``True``.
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

    def to_evidence(self) -> dict:
        """JSON-serializable summary (for ``Outcome.evidence``)."""
        return {"verdict": self.verdict, "domain": {k: list(v) for k, v in self.domain.items()}, "boxes": self.boxes,
                "max_depth": self.max_depth, "seconds": round(self.seconds, 4),
                "min_lower_bound": None if self.min_lower == float("inf") else self.min_lower,
                "witness": self.witness, "witness_value": self.witness_value, "reason": self.reason,
                "options": self.options}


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
                   split: str = "influence") -> Certificate:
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

    Returns
    -------
    Certificate
        ``verdict`` True / False (with a rigorous witness) / None (budget).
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
            min_lower = lb if min_lower is None or lb < min_lower else min_lower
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
    return cert


# ----- Lemma 3 ------------------------------------------------------------------------------------------
#: realistic mirror sizes and heights (metres): focus-vertex distance, focus-camera distance, height
MIRROR_RANGES = {"d_fv": ("1/200", "1/10"), "d": ("1/100", "1/2"), "a": ("1/10", "2")}
#: radii of the reduced space covered: [0, 10] (ten capture radii at the default l = 1)
R_RANGE = ("0", "10")


def mirror_domain(ranges: Mapping[str, tuple[Number, Number]] = MIRROR_RANGES, max_boxes: int = 20_000) -> dict:
    """Boxes of ``(xi, psi, z0)`` containing the printed table's image of the mirror ranges, proven by Arb.

    Parabolic: ``xi = 1``, ``psi = 2 d_fv - 1`` (linear: the end points are exact).
    Hyperbolic: ``xi = d / sqrt(d^2 + 4 d_fv^2)``, ``psi = d (1 - 2 d_fv) / sqrt(d^2 + 4 d_fv^2)``; the
    bounds ``xi_lo < xi < 1``, ``psi_lo < psi < psi_hi`` (decimals rounded outward from the corner
    values) are each proven by :func:`prove_positive` over the ``(d, d_fv)`` box. ``z0 = -(a + d)``.

    Parameters
    ----------
    ranges : mapping
        ``d_fv``, ``d``, ``a`` -> (lo, hi).
    max_boxes : int
        Budget of each containment proof.

    Returns
    -------
    dict
        ``{"parabolic": {xi, psi, z0}, "hyperbolic": {...}, "proofs": [...], "proven": bool}`` with
        interval end points as strings.
    """
    import math
    dfv, dd, aa = (tuple(_q(v) for v in ranges[k]) for k in ("d_fv", "d", "a"))
    z0 = (-(aa[1] + dd[1]), -(aa[0] + dd[0]))
    para = {"xi": (fmpq(1), fmpq(1)), "psi": (2 * dfv[0] - 1, 2 * dfv[1] - 1), "z0": z0}
    ds, fs = sp.symbols("d d_fv", positive=True)
    q = sp.sqrt(ds**2 + 4 * fs**2)
    xi_h, psi_h = ds / q, ds * (1 - 2 * fs) / q

    def fl(e, dv, fv):
        return float(e.subs({ds: sp.Rational(int(dv.p), int(dv.q)), fs: sp.Rational(int(fv.p), int(fv.q))}))
    corners = [(a, b) for a in dd for b in dfv]
    xs = [fl(xi_h, a, b) for a, b in corners]
    ps = [fl(psi_h, a, b) for a, b in corners]
    xi_lo = _q(Fraction(math.floor(min(xs) * 1000), 1000))
    psi_lo = _q(Fraction(math.floor(min(ps) * 1000), 1000))
    psi_hi = _q(Fraction(math.ceil(max(ps) * 1000), 1000))
    box = {"d": dd, "d_fv": dfv}
    proofs = []
    for name, expr in ((f"xi - {xi_lo}", xi_h - sp.Rational(str(xi_lo))), ("1 - xi", 1 - xi_h),
                       (f"psi - {psi_lo}", psi_h - sp.Rational(str(psi_lo))), (f"{psi_hi} - psi", sp.Rational(str(psi_hi)) - psi_h)):
        c = prove_positive(ArbFunction.from_sympy(expr, [ds, fs]), box, max_boxes=max_boxes)
        proofs.append({"claim": f"{name} > 0 on the (d, d_fv) box", "verdict": c.verdict, "boxes": c.boxes,
                       "seconds": round(c.seconds, 4)})
    hyp = {"xi": (xi_lo, fmpq(1)), "psi": (psi_lo, psi_hi), "z0": z0}

    def s(b):
        return {k: (str(v[0]), str(v[1])) for k, v in b.items()}
    return {"ranges_m": {k: tuple(map(str, v)) for k, v in ranges.items()}, "parabolic": s(para), "hyperbolic": s(hyp),
            "proofs": proofs, "proven": all(p["verdict"] is True for p in proofs)}


def lemma3_functions() -> dict[str, ArbFunction | sp.Expr]:
    """The Lemma 3 derivative (from ``derivations.camera.radial_map``) and its factors, as Arb functions.

    Returns
    -------
    dict
        ``full``: ``dg/dr`` in ``(r, xi, psi, z0)``, exactly ``sp.diff(g, r)`` (unsimplified);
        ``full_k``: the same with ``psi = k - xi`` (coordinates ``(r, xi, k, z0)``);
        ``core``: ``xi z0^2 - z0 sqrt(r^2 + z0^2)``; ``q``: ``sqrt(r^2+z0^2)``; ``den``:
        ``xi sqrt(r^2+z0^2) - z0``; ``k``: ``xi + psi``; ``residual``: the SymPy residual of
        ``dg/dr = (xi+psi) core / (q den^2)`` (zero when the factorization is exact).
    """
    from derivations.camera import radial_map, xi_unit
    from derivations.symbols import psi, r, xi, z0
    R = radial_map()
    rr, xx, pp, zz, kk = sp.symbols("r xi psi z0 k", real=True)
    sub = {r: rr, xi_unit: xx, xi: xx, psi: pp, z0: zz}
    dg = R.dg.subs(sub, simultaneous=True)
    q = sp.sqrt(rr**2 + zz**2)
    core = R.core.subs(sub, simultaneous=True)
    den = xx * q - zz
    resid = sp.simplify(dg - (xx + pp) * core / (q * den**2))
    return {"full": ArbFunction.from_sympy(dg, [rr, xx, pp, zz]),
            "full_k": ArbFunction.from_sympy(dg.subs(pp, kk - xx), [rr, xx, kk, zz]),
            "core": ArbFunction.from_sympy(core, [rr, xx, zz]), "q": ArbFunction.from_sympy(q, [rr, zz]),
            "den": ArbFunction.from_sympy(den, [rr, xx, zz]), "k": ArbFunction.from_sympy(xx + pp, [xx, pp]),
            "residual": resid, "dg": dg}


def lemma3_certificate(r_range: tuple[Number, Number] = R_RANGE, ranges: Mapping = MIRROR_RANGES, full: bool = True,
                       max_boxes: int = 1_000_000, derivative: bool = True, monotone: bool = True,
                       full_r_range: tuple[Number, Number] | None = None) -> dict:
    """Certify ``dg/dr > 0`` on the mirror-family boxes of :func:`mirror_domain`, by factors and (optionally) in full.

    Parameters
    ----------
    r_range : (lo, hi)
        Radii of the reduced space covered.
    ranges : mapping
        Mirror ranges (see :data:`MIRROR_RANGES`).
    full : bool
        Also run the branch-and-bound on the full (unsimplified) derivative.
    full_r_range : (lo, hi), optional
        Radii for the full-derivative route (default ``r_range``; a quick run uses a shorter one).
    max_boxes : int
        Budget per branch-and-bound run.
    derivative, monotone : bool
        Refinements passed to :func:`prove_positive`.

    Returns
    -------
    dict
        ``proven`` (all certificates True), ``refuted`` (some verdict False: a rigorous point with
        ``dg/dr <= 0``), ``domain`` (the family boxes), ``factor`` and ``full`` results per family,
        total ``boxes`` and ``seconds``.
    """
    t0 = time.perf_counter()
    dom = mirror_domain(ranges)
    fns = lemma3_functions()
    rlo, rhi = r_range
    flo, fhi = r_range if full_r_range is None else full_r_range
    out = {"domain": dom, "r": (str(_q(rlo)), str(_q(rhi))), "r_full": (str(_q(flo)), str(_q(fhi))),
           "factorization_exact": fns["residual"] == 0, "factor": {}, "full": {}}
    verdicts = []
    ok = dom["proven"] and out["factorization_exact"]
    boxes = sum(p["boxes"] for p in dom["proofs"])
    for fam in ("parabolic", "hyperbolic"):
        b = dom[fam]
        base = {"r": (rlo, rhi), "xi": b["xi"], "z0": b["z0"]}
        facs = {"k = xi + psi": (fns["k"], {"xi": b["xi"], "psi": b["psi"]}),
                "core = xi z0^2 - z0 sqrt(r^2+z0^2)": (fns["core"], base),
                "q = sqrt(r^2+z0^2)": (fns["q"], {"r": (rlo, rhi), "z0": b["z0"]}),
                "den = xi sqrt(r^2+z0^2) - z0": (fns["den"], base)}
        res = {}
        for name, (fn, bx) in facs.items():
            c = prove_positive(fn, bx, max_boxes=max_boxes)
            res[name] = c.to_evidence()
            ok = ok and c.verdict is True
            verdicts.append(c.verdict)
            boxes += c.boxes
        out["factor"][fam] = res
        if full:
            c = prove_positive(fns["full"], {**base, "r": (flo, fhi), "psi": b["psi"]}, max_boxes=max_boxes,
                               derivative=derivative, monotone=monotone)
            out["full"][fam] = c.to_evidence()
            ok = ok and c.verdict is True
            verdicts.append(c.verdict)
            boxes += c.boxes
    out["proven"] = bool(ok)
    out["refuted"] = any(v is False for v in verdicts)
    out["boxes"] = boxes
    out["seconds"] = time.perf_counter() - t0
    return out


# ----- Observation 6.2 (2d) -------------------------------------------------------------------------
def observation_6_2_certificate(params, max_boxes: int = 200_000, derivative: bool = True) -> dict:
    """Certify ``F(r, phi) < 0`` (Eq. (A.2)) on ``[0, phi_hi] x [0, l]`` with ``phi_hi >= phi_TS`` rigorous.

    The parameters are taken exactly (``params.exact()``: shortest decimals). ``phi_TS`` is the
    polar angle ``atan(x_end / y_end)`` of the TS/BS junction (``derivations.paths.barrier().end``),
    enclosed in Arb; ``phi_hi`` is a dyadic number above its enclosure. Since ``F < 0`` on the
    closed box, ``F_phi`` has no root in ``(0, l]`` (indeed in ``[0, l]``) for every ``phi`` in
    ``[0, phi_TS]``, the endpoints included: every positive root exceeds ``l`` (Observation 6.2 (2d)).

    Parameters
    ----------
    params : GameParameters
        The game (``l``, ``b``, ``Vp_max``, ``Ve_max``).
    max_boxes : int
        Budget of the branch-and-bound.
    derivative : bool
        Use the mean-value form and monotonicity.

    Returns
    -------
    dict
        ``proven``, ``phi_TS`` (enclosure), ``phi_hi``, the certificate and the exact parameters.
    """
    from derivations.paths import barrier
    from derivations.printed import quartic_A2
    from derivations.symbols import Ve, Vp, b, l, phi, r, rho_v
    ex = params.exact()
    num = {l: sp.Rational(str(ex["l"])), b: sp.Rational(str(ex["b"])), Vp: sp.Rational(str(ex["Vp_max"])),
           Ve: sp.Rational(str(ex["Ve_max"]))}
    num[rho_v] = num[Ve] / num[Vp]
    xe, ye = (sp.nsimplify(sp.sympify(e).subs(num)) for e in barrier().end)
    fx = _compile([xe, ye], [])
    xa, ya = fx()
    if not (xa > 0 and ya > 0):
        return {"proven": False, "reason": "the TS/BS junction is not in the open first quadrant"}
    phi_ts = (xa / ya).atan()
    up = phi_ts.upper()
    phi_hi = fmpq(int(float(up) * 2**20) + 1, 2**20)   # dyadic, > the enclosure's upper end
    assert arb(phi_hi) > phi_ts
    pp, rr = sp.symbols("phi r", real=True)
    F = sp.expand(quartic_A2().subs(num).subs({phi: pp, r: rr}, simultaneous=True))
    fn = ArbFunction.from_sympy(-F, [pp, rr])
    c = prove_positive(fn, {"phi": (0, phi_hi), "r": (0, num[l])}, max_boxes=max_boxes, derivative=derivative,
                       monotone=derivative)
    return {"proven": c.verdict is True, "phi_TS": phi_ts.str(12, radius=True), "phi_TS_deg": float(phi_ts) * 180 / 3.141592653589793,
            "phi_hi": str(phi_hi), "junction": [str(xe), str(ye)],
            "params_exact": {str(k): str(v) for k, v in num.items()}, "certificate": c.to_evidence(),
            "statement": f"-F(r, phi) > 0 for phi in [0, {phi_hi}] (contains [0, phi_TS]) and r in [0, {num[l]}]"}


# ----- Observation 6.2 (2d) by an exactly validated SOS (Putinar) certificate -------------------------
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


def observation_6_2_sos(params, denominator: int = 2**24) -> dict:
    """Certify ``F < 0`` on the closed sector ``r <= l``, ``0 <= phi <= phi_TS`` by an exact SOS identity.

    In Cartesian coordinates ``F = x^2((b+x)^2 + y^2) - (l(b+x) - b rho_v y)^2`` (Eq. (A.2); the
    ``lemma-10`` check proves the two forms identical). The sector is
    ``K = {x >= 0, y >= 0, t y - x >= 0, l^2 - x^2 - y^2 >= 0}`` with ``t = x_end / y_end =
    tan(phi_TS)`` when that is rational (the default parameters: ``t = 53/96``), otherwise a
    rational upper bound (``K`` then contains the sector). A Putinar certificate
    ``-F = s0 + sum_i s_i g_i`` (``g_i`` the constraints and their pairwise products of degree 2,
    ``s_i`` SOS) is found with cvxpy + Clarabel, rounded to rationals, the identity is made exact
    by the least-norm correction of ``s0``'s Gram matrix, and every Gram matrix is checked
    positive definite by an exact rational LDL^T. Then ``-F >= s0 >= lambda_min(Q0) > 0`` on ``K``.

    Parameters
    ----------
    params : GameParameters
        The game; taken exactly (shortest decimals).
    denominator : int
        Rounding grid of the multipliers' Gram matrices.

    Returns
    -------
    dict
        ``proven``, the sector, the solver status, the smallest exact LDL pivot of each Gram matrix,
        the residual of the identity (``"0"`` when exact) and the time.
    """
    import cvxpy as cp
    import numpy as np
    from derivations.paths import barrier
    from derivations.symbols import Ve, Vp, b, l
    t0 = time.perf_counter()
    ex = params.exact()
    L, B_, VP, VE = (sp.Rational(str(ex[k])) for k in ("l", "b", "Vp_max", "Ve_max"))
    rho = VE / VP
    xe, ye = (sp.nsimplify(sp.sympify(e).subs({l: L, b: B_, Vp: VP, Ve: VE})) for e in barrier().end)
    if not (sp.sympify(xe).is_positive and sp.sympify(ye).is_positive):
        return {"proven": False, "reason": "the TS/BS junction is not in the open first quadrant", "seconds": time.perf_counter() - t0}
    tan_ts = sp.nsimplify(xe / ye)
    if tan_ts.is_Rational:
        t = tan_ts
    else:
        up = (_compile([tan_ts], [])()[0]).upper()
        t = sp.Rational(int(float(up) * 2**30) + 1, 2**30)
        assert arb(_q(t)) > _compile([tan_ts], [])()[0]
    x, y = sp.symbols("x y", real=True)
    F = sp.expand(x**2 * ((B_ + x) ** 2 + y**2) - (L * (B_ + x) - B_ * rho * y) ** 2)
    from derivations.printed import quartic_A2
    from derivations.quartic import polar
    from derivations.symbols import phi as phi_s, r as r_s, rho_v as rho_s, x as x_s, y as y_s
    a2 = quartic_A2().subs({l: L, b: B_, rho_s: rho})
    same = sp.simplify(sp.expand_trig(polar(F.subs({x: x_s, y: y_s})) - a2)) == 0
    target = sp.Poly(-F, x, y)
    g_lin = [x, y, t * y - x]
    gs = [L**2 - x**2 - y**2] + g_lin + [sp.expand(a * c) for a, c in itertools.combinations(g_lin, 2)]
    B0 = [x**i * y**j for i in range(3) for j in range(3 - i)]
    B1 = [sp.Integer(1), x, y]
    Q0 = cp.Variable((6, 6), PSD=True)
    Qs = [cp.Variable((3, 3), PSD=True) for _ in gs]
    eqs: dict = {}
    for i, a in enumerate(B0):
        for j, c in enumerate(B0):
            m = sp.Poly(a * c, x, y).monoms()[0]
            eqs[m] = eqs.get(m, 0) + Q0[i, j]
    for g, Q in zip(gs, Qs):
        for i, a in enumerate(B1):
            for j, c in enumerate(B1):
                for m, cf in sp.Poly(sp.expand(a * c * g), x, y).terms():
                    eqs[m] = eqs.get(m, 0) + float(cf) * Q[i, j]
    T = dict(target.terms())
    cons = [Q0 >> 1e-3 * np.eye(6)] + [Q >> 1e-5 * np.eye(3) for Q in Qs]
    cons += [e == float(T.get(m, 0)) for m, e in eqs.items()]
    prob = cp.Problem(cp.Minimize(0), cons)
    try:
        prob.solve(solver=cp.CLARABEL)
    except cp.SolverError as exc:  # pragma: no cover - solver failure is reported, not raised
        return {"proven": False, "reason": f"solver error: {exc}"}
    del phi_s, r_s
    out = {"sector": f"x >= 0, y >= 0, {t} y - x >= 0, x^2 + y^2 <= {L**2}", "t": str(t), "tan_phi_TS": str(tan_ts),
           "cartesian_form_equals_A2": bool(same),
           "solver_status": prob.status, "multipliers": [str(g) for g in gs]}
    if prob.status not in ("optimal", "optimal_inaccurate"):
        out.update(proven=False, reason="the SDP found no certificate", seconds=time.perf_counter() - t0)
        return out

    def rnd(M):
        M = np.asarray(M)
        n = M.shape[0]
        return [[Fraction(round(float((M[i, j] + M[j, i]) / 2) * denominator), denominator) for j in range(n)] for i in range(n)]
    Qr = [rnd(Q.value) for Q in Qs]
    rem = -F
    for g, Q in zip(gs, Qr):
        s_ = sum(sp.Rational(Q[i][j].numerator, Q[i][j].denominator) * B1[i] * B1[j] for i in range(3) for j in range(3))
        rem -= sp.expand(s_ * g)
    rem = dict(sp.Poly(sp.expand(rem), x, y).terms())
    Q0r = rnd(Q0.value)
    classes: dict = {}
    for i, a in enumerate(B0):
        for j, c in enumerate(B0):
            classes.setdefault(sp.Poly(a * c, x, y).monoms()[0], []).append((i, j))
    extra = set(rem) - set(classes)
    if any(rem[m] != 0 for m in extra):
        out.update(proven=False, reason="the remainder has monomials outside s0's support")
        return out
    for m, cells in classes.items():
        want = Fraction(str(sp.Rational(rem.get(m, 0))))
        have = sum(Q0r[i][j] for i, j in cells)
        corr = (want - have) / len(cells)
        for i, j in cells:
            Q0r[i][j] += corr
    # the identity, exactly
    s0 = sum(sp.Rational(Q0r[i][j].numerator, Q0r[i][j].denominator) * B0[i] * B0[j] for i in range(6) for j in range(6))
    total = s0
    for g, Q in zip(gs, Qr):
        total += sum(sp.Rational(Q[i][j].numerator, Q[i][j].denominator) * B1[i] * B1[j] for i in range(3) for j in range(3)) * g
    resid = sp.expand(total + F)
    sym = all(Q0r[i][j] == Q0r[j][i] for i in range(6) for j in range(6))
    piv0 = _ldl_pivots(Q0r)
    pivs = [_ldl_pivots(Q) for Q in Qr]
    ok = same and resid == 0 and sym and all(p > 0 for p in piv0) and all(p > 0 for ps in pivs for p in ps)
    out.update(proven=bool(ok), identity_residual=str(resid), gram_s0_min_pivot=str(min(piv0)),
               gram_multiplier_min_pivots=[str(min(ps)) for ps in pivs], seconds=time.perf_counter() - t0,
               statement=(f"-F = s0 + sum s_i g_i exactly, all Gram matrices positive definite (exact LDL^T): F < 0 on {out['sector']}"
                          if ok else "validation failed"))
    return out
