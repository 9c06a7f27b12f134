"""The claimed values the reply bound of :mod:`verify.paper.certify.reply` is compared with, enclosed rigorously.

On the US the synthesis' value is ``V = (|y| - l)/(Vp - Ve)`` exactly (:func:`us_value`). In Region III the
synthesis' (and the closed loop's) value is ``(q - l)/(Vp - Ve) + sigma`` for the rotating characteristic from the
US point ``(0, q)`` that reaches the state after the retro-time ``sigma`` (rotate in place until aligned, then
straight along the US, against the evader's strategy; Sec. 4, Table 1), enclosed by a Krawczyk test on that 2 x 2
system (:func:`region3_value_enclosure`), started from the synthesis' own inversion
(:func:`synthesis_value_enclosure`) or, without the synthesis' tables, from a scan along the line of characteristics
whose value is the synthesis' float ``V`` (:func:`value_enclosure_from_float`; the root is accepted as the
synthesis' only when its enclosed value agrees with that float).
"""
from __future__ import annotations

import math
from functools import lru_cache
from typing import Mapping

import numpy as np
import sympy as sp
from flint import arb, fmpq

from derivations.paths import rotating_path
from derivations.symbols import Ve as Ve_, Vp as Vp_, b as b_
from verify.prover.arb import ArbFunction, Number, to_fmpq
from verify.paper.certify.reply import _q

__all__ = ["us_value", "region3_value_enclosure", "synthesis_value_enclosure", "value_enclosure_from_float"]


def us_value(params_exact: Mapping[str, Number], speed: Number, y: Number) -> fmpq:
    """The printed value on the US, ``(|y| - l)/(Vp - Ve)`` (Sec. 4.2, Lemma 5), as an exact rational."""
    l, Vp, v, yy = to_fmpq(params_exact["l"]), to_fmpq(params_exact["Vp_max"]), to_fmpq(speed), to_fmpq(y)
    return (abs(yy) - l) / (Vp - v)


def _region3_system(l, b, Vp, V):
    """SymPy: the Region III characteristic from ``(0, q)`` after retro-time ``sigma`` minus the state ``(x0, y0)``,
    and its value.

    The costate leaving the US (``characteristics.us_tributary_costate``): ``V_y = 1/(Vp - V)``,
    ``V_x = (a + V sqrt(1 + V_y^2 (a^2 - V^2)))/(a^2 - V^2)`` with ``a = Vp q / b``; the evader runs along it,
    the pursuer turns in place (:func:`derivations.paths.rotating_path`), and the value is
    ``(q - l)/(Vp - V) + sigma`` (``Synthesis.families``, Region III).
    """
    q, sg, x0, y0 = sp.symbols("q sigma x0 y0", positive=True)   # q >= y_c, sigma > 0 in Region III
    a = Vp * q / b
    Vy = 1 / (Vp - V)
    Vx = (a + V * sp.sqrt(1 + Vy**2 * (a**2 - V**2))) / (a**2 - V**2)
    n = sp.sqrt(Vx**2 + Vy**2)
    R = rotating_path()
    px0, py0, st, ct, sig = R.symbols
    at = {Ve_: V, Vp_: Vp, b_: b, px0: 0, py0: q, st: Vx / n, ct: Vy / n, sig: sg}
    F1, F2 = R.x.subs(at) - x0, R.y.subs(at) - y0
    return (q, sg, x0, y0), (F1, F2), (q - l) / (Vp - V) + sg


@lru_cache(maxsize=16)
def _region3_functions(l: str, b: str, Vp: str, V: str):
    """The compiled system of :func:`_region3_system` at exact parameters (Arb with gradients, and floats)."""
    (q, sg, x0, y0), (F1, F2), val = _region3_system(*(sp.Rational(v) for v in (l, b, Vp, V)))
    xs = [q, sg, x0, y0]
    f1, f2 = ArbFunction.from_sympy(F1, xs), ArbFunction.from_sympy(F2, xs)
    fv = ArbFunction.from_sympy(val, xs, gradient=False)
    num = sp.lambdify(xs, [F1, F2, sp.diff(F1, q), sp.diff(F1, sg), sp.diff(F2, q), sp.diff(F2, sg)], "math")
    return f1, f2, fv, num


@lru_cache(maxsize=16)
def _region3_residual(l: str, b: str, Vp: str, V: str):
    """The residual ``(F1, F2)`` of :func:`_region3_system` as a NumPy function (the vectorized start scan)."""
    (q, sg, x0, y0), (F1, F2), _ = _region3_system(*(sp.Rational(v) for v in (l, b, Vp, V)))
    return sp.lambdify([q, sg, x0, y0], [F1, F2], "numpy")


def region3_value_enclosure(params_exact: Mapping[str, Number], speed: Number, x: float, y: float,
                            guess: tuple[float, float], radius: Number = "1e-8") -> dict:
    """Enclose the Region III value of the synthesis at ``(x, y)`` (by symmetry ``(|x|, |y|)``) by a Krawczyk test.

    The value is ``(q - l)/(Vp - V) + sigma`` at the root ``(q, sigma)`` of the characteristic's equations
    (:func:`_region3_system`); ``guess`` is the synthesis' own inversion (``Synthesis._invert``), Newton-polished
    in floating point. The Krawczyk operator ``K = z - Y F(z) + (I - Y J(Z))(Z - z)`` on the box ``Z`` of the
    given radius around it, ``Y`` the inverse of the float Jacobian at the centre, ``J(Z)`` the Arb
    enclosure of the Jacobian: ``K`` inside ``Z`` proves a unique root in ``Z``, and the value is enclosed
    over ``K``.

    Parameters
    ----------
    params_exact : mapping
        ``l``, ``b``, ``Vp_max`` exact.
    speed : number
        The evader speed of the partition (``Ve_max`` or the lower ``Ve``).
    x, y : float
        The state (its shortest decimals are taken exactly).
    guess : (float, float)
        ``(q, sigma)`` near the root.
    radius : number
        Half width of the Krawczyk box.

    Returns
    -------
    dict
        ``proven`` (bool), ``value`` (the ``arb`` enclosure or ``None``), ``q``, ``sigma`` (strings), ``reason``.
    """
    f1, f2, fv, num = _region3_functions(*(str(_q(params_exact[k])) for k in ("l", "b", "Vp_max")), str(_q(speed)))
    X0 = [_q(abs(float(v))) for v in (x, y)]
    x0f, y0f = (float(v) for v in X0)
    z = np.array(guess, float)
    out = {"proven": False, "value": None, "q": None, "sigma": None, "box_radius": str(_q(radius)), "reason": ""}
    try:
        for _ in range(8):   # Newton polish (the synthesis inverts to ~1e-9)
            a1, a2, j11, j12, j21, j22 = num(z[0], z[1], x0f, y0f)
            z = z - np.linalg.solve([[j11, j12], [j21, j22]], [a1, a2])
        _, _, j11, j12, j21, j22 = num(z[0], z[1], x0f, y0f)
        Yf = np.linalg.inv([[j11, j12], [j21, j22]])
    except (ValueError, ZeroDivisionError, np.linalg.LinAlgError, OverflowError) as exc:
        out["reason"] = f"no float root near the synthesis' inversion ({type(exc).__name__})"
        return out
    if not np.all(np.isfinite(Yf)) or not np.all(np.isfinite(z)):
        out["reason"] = "no float root near the synthesis' inversion"
        return out
    Y = [[arb(_q(float(Yf[i, j]))) for j in range(2)] for i in range(2)]
    zc = [_q(float(v)) for v in z]
    r = _q(radius)
    Zc = [arb(v) for v in zc] + [arb(v) for v in X0]
    Z = [arb.union(arb(v - r), arb(v + r)) for v in zc] + [arb(v) for v in X0]
    Fc = [f1.value(*Zc), f2.value(*Zc)]
    J = [list(f1.gradient(*Z))[:2], list(f2.gradient(*Z))[:2]]
    dz = arb(0, arb(r).upper())
    K = []
    for i in range(2):
        Ki = Zc[i] - (Y[i][0] * Fc[0] + Y[i][1] * Fc[1])
        for j in range(2):
            M = (1 if i == j else 0) - (Y[i][0] * J[0][j] + Y[i][1] * J[1][j])
            Ki = Ki + M * dz
        K.append(Ki)
    inside = all(K[i].is_finite() and K[i].lower() > Z[i].lower() and K[i].upper() < Z[i].upper() for i in range(2))
    out.update(proven=bool(inside), q=K[0].str(20, radius=True), sigma=K[1].str(20, radius=True))
    if inside:
        out["value"] = fv.value(K[0], K[1], *Zc[2:])
    else:
        out["reason"] = "the Krawczyk image is not inside the box: no rigorous root there"
    return out


def synthesis_value_enclosure(Sy, params_exact: Mapping[str, Number], x: float, y: float) -> dict:
    """An Arb enclosure of the synthesis' value ``V`` at ``(x, y)`` where it has a closed form: the US (exact) and
    Region III (:func:`region3_value_enclosure`, from the synthesis' own inversion of its Region III family).

    Parameters
    ----------
    Sy : Synthesis
        The synthesis of ``P(speed)``.
    params_exact : mapping
        The exact parameters.
    x, y : float
        The state.

    Returns
    -------
    dict
        ``value`` (``arb`` or ``None``), ``family`` (the synthesis' code), ``how`` (the closed form used),
        ``float_V`` (the synthesis' float value), ``reason`` when ``value`` is ``None`` or the float value
        lies outside the enclosure (beyond 1e-8 (1 + V): the synthesis' inversion tolerance).
    """
    S = Sy.partition.surfaces
    F = Sy.value(np.array([float(x)]), np.array([float(y)]))
    fam, Vf = int(F.family[0]), float(F.V[0])
    out = {"value": None, "family": Sy.REGION_NAMES.get(fam, str(fam)), "float_V": Vf, "how": None, "reason": ""}
    speed = _q(S.speed)
    if fam == 2:
        out.update(value=arb(us_value(params_exact, speed, y)), how="US: (|y| - l)/(Vp - Ve), exact")
    elif fam == 5:
        data = next(d for d in Sy._tables if d[0].code == 5)
        q, sig, ok = Sy._invert(data[0], data, np.array([[abs(float(x))], [abs(float(y))]]))
        if not ok[0]:
            out["reason"] = "the synthesis' Region III inversion did not converge"
            return out
        try:
            r = region3_value_enclosure(params_exact, speed, x, y, (float(q[0]), float(sig[0])))
        except (NotImplementedError, ArithmeticError, ValueError) as exc:   # a closed form Arb cannot evaluate here
            out["reason"] = f"the Region III closed form could not be enclosed: {type(exc).__name__}: {exc}"
            return out
        out.update(krawczyk={k: r[k] for k in ("proven", "q", "sigma", "box_radius", "reason")})
        if not r["proven"]:
            out["reason"] = r["reason"]
            return out
        out.update(value=r["value"], how=("Region III: (q - l)/(Vp - Ve) + sigma on the characteristic from (0, q), "
                                          "Krawczyk-enclosed (rotate in place sigma, then straight along the US)"))
    else:
        out["reason"] = f"no closed-form enclosure of the synthesis' value in family {out['family']}"
        return out
    v = out["value"]
    if not (v - Vf).contains(0) and abs(float(v.mid()) - Vf) > 1e-8 * (1 + abs(Vf)):
        out["reason"] = f"the synthesis' float V = {Vf!r} lies outside the enclosure {v.str(12, radius=True)}"
        out["value"] = None
    return out


def value_enclosure_from_float(params_exact: Mapping[str, Number], speed: Number, x: float, y: float, V_float: float,
                               family: str = "III", n_scan: int = 400) -> dict:
    """An Arb enclosure of the synthesis' value at ``(x, y)`` identified by its float value, without the synthesis' tables.

    The same closed forms as :func:`synthesis_value_enclosure` (the US exactly, Region III by the Krawczyk test of
    :func:`region3_value_enclosure`), for a caller that has the synthesis' float ``V`` (``partition-ocp``'s solves,
    read from their file cache) but not the synthesis itself, whose tables cost about two seconds per parameter
    set. The Region III start for the Krawczyk test is found on the line ``q = l + (Vp - Ve)(V_float - sigma)``
    (where the characteristic's value is ``V_float``): the ``sigma`` of a scan that makes the characteristic's
    residual smallest, Newton-polished in two dimensions. The root the test proves is the characteristic's; it
    is the synthesis' one when its value agrees with ``V_float`` to ``1e-8 (1 + V)`` (the synthesis' inversion
    tolerance), which is checked: otherwise there is no enclosure.

    Parameters
    ----------
    params_exact : mapping
        ``l``, ``b``, ``Vp_max`` exact.
    speed : number
        The evader speed of the partition.
    x, y : float
        The state.
    V_float : float
        The synthesis' float value there.
    family : {"III", "US"}
        The family whose closed form is used (``"US"`` needs ``x == 0``).
    n_scan : int
        Points of the ``sigma`` scan.

    Returns
    -------
    dict
        ``value`` (``arb`` or ``None``), ``family``, ``how``, ``float_V``, ``reason`` (why ``value`` is ``None``),
        ``krawczyk`` (Region III: the test's box and root).
    """
    out = {"value": None, "family": family, "float_V": float(V_float), "how": None, "reason": ""}
    Vf = float(V_float)
    if not math.isfinite(Vf):
        out["reason"] = "no finite synthesis value"
        return out
    if family == "US":
        if float(x) != 0.0:
            out["reason"] = "the US closed form holds on the axis x = 0 only"
            return out
        out.update(value=arb(us_value(params_exact, speed, y)), how="US: (|y| - l)/(Vp - Ve), exact")
    elif family == "III":
        l, b, Vp = (_q(params_exact[k]) for k in ("l", "b", "Vp_max"))
        V = _q(speed)
        resid = _region3_residual(str(l), str(b), str(Vp), str(V))
        lf, vpf, vf = float(l), float(Vp), float(V)
        x0, y0 = abs(float(x)), abs(float(y))
        # sigma on a linear and a geometric grid (a state beside the US has a short retro-time)
        sgs = np.unique(np.concatenate([np.linspace(0.0, Vf, n_scan + 2)[1:-1], Vf * np.geomspace(1e-7, 0.5, n_scan // 2)]))
        with np.errstate(all="ignore"):   # outside the closed form's domain: nan, dropped
            F1, F2 = resid(lf + (vpf - vf) * (Vf - sgs), sgs, x0, y0)
            res = np.hypot(np.asarray(F1, float), np.asarray(F2, float))
        res[~np.isfinite(res)] = np.inf
        # the scan's local minima, smallest residual first: the root whose value is V_float is near one of them
        loc = [i for i in range(sgs.size) if res[i] < np.inf and (i == 0 or res[i] <= res[i - 1])
               and (i == sgs.size - 1 or res[i] <= res[i + 1])]
        loc.sort(key=lambda i: res[i])
        if not loc:
            out["reason"] = "no Region III characteristic with this value reaches the state (scan)"
            return out
        tried = []
        for i in loc[:4]:
            sg = float(sgs[i])
            try:
                r = region3_value_enclosure(params_exact, speed, x, y, (lf + (vpf - vf) * (Vf - sg), sg))
            except (NotImplementedError, ArithmeticError, ValueError) as exc:
                tried.append(f"{type(exc).__name__}: {exc}")
                continue
            out["krawczyk"] = {k: r[k] for k in ("proven", "q", "sigma", "box_radius", "reason")}
            if not r["proven"]:
                tried.append(r["reason"] or "the Krawczyk test did not prove a root")
                continue
            v = r["value"]
            if not (v - Vf).contains(0) and abs(float(v.mid()) - Vf) > 1e-8 * (1 + abs(Vf)):
                tried.append(f"a root of another value, {v.str(12, radius=True)}")
                continue
            out.update(value=v, how=("Region III: (q - l)/(Vp - Ve) + sigma on the characteristic from (0, q), "
                                     "Krawczyk-enclosed, identified with the synthesis by its float value"))
            break
        if out["value"] is None:
            out["reason"] = (f"no Region III characteristic of value {Vf!r} proven through the state "
                             f"({len(tried)} start(s): {'; '.join(tried)})")
            return out
    else:
        out["reason"] = f"no closed-form enclosure of the synthesis' value in family {family}"
        return out
    v = out["value"]
    if not (v - Vf).contains(0) and abs(float(v.mid()) - Vf) > 1e-8 * (1 + abs(Vf)):
        out["reason"] = (f"the synthesis' float V = {Vf!r} lies outside the enclosure {v.str(12, radius=True)}: "
                         "not the synthesis' characteristic")
        out["value"] = None
    return out
