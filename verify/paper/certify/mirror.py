"""A rigorous witness against the printed hyperbolic mirror entry (Sec. 6.1 table; ``mirror-table``).

The ray trace of :mod:`verify.paper.image.mirrors` finds the mirror point of a world point by bisection on
the law-of-reflection residual in the meridian plane, in floating point. Here the same residual is
written in SymPy (the sheet ``z = h(R) = -c + a sqrt(1 + R^2/b^2)`` of the hyperboloid with foci ``0``
and ``(0, 0, -d)``, the incoming ray from the world point, the mirror normal, the reflected ray and the
direction to the pinhole at ``(0, 0, -d)``) and evaluated in Arb balls with exact rational inputs:

* the residual has opposite enclosed signs at two rational radii ``t1 < t2`` around the float root and
  the reflected ray points at the pinhole (enclosed dot product ``> 0``), so a reflection point lies in
  ``[t1, t2]`` (intermediate value theorem), and its image radius ``f t / (h(t) + d)`` lies in the Arb
  enclosure over that interval;
* the printed unified model ``pi_{xi,psi}`` (``derivations.camera.projection``, the printed ``(xi, psi)``
  of ``derivations.printed.mirror_table``) is enclosed at the same world points.

Two readings of ``d_fv``, two witnesses (the paper's claim is that the entry reproduces the mirror's
images up to the camera's scale):

* ``d_fv`` the focus-to-vertex distance (as the paper says): for two world points on one plane the
  ratio of the traced image radii and the ratio of the model's are enclosed in disjoint balls, so no
  common scale maps the model's images onto the traced ones;
* ``d_fv = p`` (a quarter of the latus rectum, the reading under which ``xi`` is right) with ``p > 1``:
  ``xi + psi < 0`` exactly, the model's image of a point with ``x > 0`` has ``x_bar < 0`` (enclosed)
  while the traced image has ``x_bar > 0`` (enclosed): no positive scale maps one onto the other.
"""
from __future__ import annotations

import time
from functools import lru_cache

import sympy as sp
from flint import arb

from verify.prover.arb import ArbFunction, enclosure, to_fmpq
from verify.prover.record import certificate_record
from derivations.camera import projection
from derivations.printed import mirror_table
from derivations.symbols import d as d_sym, d_fv as d_fv_sym, psi, xi
from verify.paper.image.mirrors import HyperbolicMirror

__all__ = ["hyperbolic_witness"]


@lru_cache(maxsize=None)
def _meridian() -> dict:
    """The law-of-reflection residual, its dot product and the image radius, as Arb functions of ``(t, R, z, a, b, d, f)``."""
    t, R, z, a, b, d, f = sp.symbols("t R z a b d f", real=True)
    c = d / 2
    h = -c + a * sp.sqrt(1 + t**2 / b**2)
    dh = sp.diff(h, t)
    iR, iz = t - R, h - z                      # incoming direction (world point -> mirror point), unnormalized
    ni = sp.sqrt(iR**2 + iz**2)
    iR, iz = iR / ni, iz / ni
    nn = sp.sqrt(1 + dh**2)
    nR, nz = -dh / nn, 1 / nn
    dot = iR * nR + iz * nz
    rR, rz = iR - 2 * dot * nR, iz - 2 * dot * nz
    wR, wz = -t, -d - h                        # towards the pinhole at (0, 0, -d)
    nw = sp.sqrt(wR**2 + wz**2)
    wR, wz = wR / nw, wz / nw
    vs = [t, R, z, a, b, d, f]
    return {"cross": ArbFunction.from_sympy(rR * wz - rz * wR, vs, gradient=False),
            "aim": ArbFunction.from_sympy(rR * wR + rz * wz, vs, gradient=False),
            "image": ArbFunction.from_sympy(f * t / (h + d), vs, gradient=False)}


@lru_cache(maxsize=None)
def _model():
    P = projection()
    px, py, pz = P.point
    return ArbFunction.from_sympy(P.composed[0], [px, py, pz, xi, psi], gradient=False)


def _ball(q) -> arb:
    return arb(to_fmpq(q))


def _traced_x_image(mirror_exact: dict, R, z, t_float: float, rel: float = 1e-9) -> dict:
    """Enclose the traced image abscissa of the world point ``(R, 0, z)``: bracket the reflection radius, then the image."""
    M = _meridian()
    a, b, d = (mirror_exact[k] for k in ("a", "b", "d"))
    f = d
    t1, t2 = to_fmpq(repr(t_float * (1 - rel))), to_fmpq(repr(t_float * (1 + rel)))
    args = lambda tt: (tt, _ball(R), _ball(z), a, b, d, f)  # noqa: E731
    c1, c2 = M["cross"].value(*args(arb(t1))), M["cross"].value(*args(arb(t2)))
    T = arb.union(arb(t1), arb(t2))
    aim = M["aim"].value(*args(T))
    img = M["image"].value(*args(T))
    bracket = bool((c1 > 0 and c2 < 0) or (c1 < 0 and c2 > 0))
    return {"t_bracket": [str(t1), str(t2)], "residual_at_ends": [c1.str(6, radius=False), c2.str(6, radius=False)],
            "aims_at_pinhole": bool(aim > 0), "bracketed": bracket and bool(aim > 0), "image": img}


def _mirror_exact(kind: str, d, v) -> dict:
    """Semi-axes of the sheet as balls: from the table's ``(d, p)`` or from ``(d, focus-to-vertex v)``."""
    D, V = _ball(d), _ball(v)
    c = D / 2
    a = ((D * D + 4 * V * V).sqrt() - 2 * V) / 2 if kind == "table" else c - V
    return {"a": a, "b": (c * c - a * a).sqrt(), "d": D}


def _printed(d, d_fv, entry=None) -> tuple[arb, arb]:
    xi_e, psi_e = mirror_table()["hyperbolic"] if entry is None else entry(d_sym, d_fv_sym)
    vals = {d_sym: sp.Rational(str(to_fmpq(d))), d_fv_sym: sp.Rational(str(to_fmpq(d_fv)))}
    return enclosure(sp.sympify(xi_e).subs(vals), sp.sympify(psi_e).subs(vals))


def hyperbolic_witness(literal: tuple = ("3/10", "1/10"), sign: tuple = ("1", "2"), height: str = "1/2",
                       radii: tuple = ("1/10", "10"), entry=None) -> dict:
    """Enclose both witnesses of the module docstring.

    Parameters
    ----------
    literal : (d, v)
        Foci distance and focus-to-vertex distance (``v < d/2``) of the mirror read literally.
    sign : (d, p)
        Foci distance and ``p > 1`` of the mirror read with ``d_fv = p``.
    height : str
        Camera height above the plane of the world points (``z0 = -(height + d)``).
    radii : (R1, R2)
        Radial coordinates of the two world points of the literal-reading witness.
    entry : callable, optional
        ``entry(d, d_fv) -> (xi, psi)`` SymPy expressions replacing the printed hyperbolic entry (for tests: the
        corrected entry must give no sign witness).

    Returns
    -------
    dict
        ``decided`` (both witnesses rigorous), per witness the enclosures, and a certificate record.
    """
    t0 = time.perf_counter()
    model = _model()
    out = {}
    # (1) d_fv read as the focus-to-vertex distance: the image ratio of two points
    d, v = literal
    mfl = HyperbolicMirror.from_focus_vertex(float(to_fmpq(d)), float(to_fmpq(v)))
    ex = _mirror_exact("vertex", d, v)
    z = -(to_fmpq(height) + to_fmpq(d))
    xi_p, psi_p = _printed(d, v, entry)
    tr, mo = [], []
    for R in radii:
        tf = mfl.trace([[float(to_fmpq(R)), 0.0, float(z)]])
        tfloat = float(tf.mirror_points[0, 0])
        tr.append(_traced_x_image(ex, R, z, tfloat))
        mo.append(model.value(_ball(R), arb(0), arb(z), xi_p, psi_p))
    ratio_t, ratio_m = tr[0]["image"] / tr[1]["image"], mo[0] / mo[1]
    disjoint = bool(ratio_t < ratio_m or ratio_t > ratio_m)
    lit_ok = all(x["bracketed"] for x in tr) and disjoint
    out["literal_reading"] = {
        "mirror": {"d": d, "focus_vertex": v}, "z0": str(z), "radii": list(radii),
        "printed_xi_psi": [xi_p.str(12), psi_p.str(12)],
        "traced": [{k: (x[k] if k != "image" else x[k].str(12)) for k in x} for x in tr],
        "model": [m.str(12) for m in mo], "ratio_traced": ratio_t.str(12), "ratio_model": ratio_m.str(12),
        "relative_ratio_gap": float(abs(ratio_m / ratio_t - 1)), "decided": lit_ok}
    # (2) d_fv read as p > 1: the sign of the image
    d2, p2 = sign
    mft = HyperbolicMirror.from_table(float(to_fmpq(d2)), float(to_fmpq(p2)))
    ex2 = _mirror_exact("table", d2, p2)
    z2 = -(to_fmpq(height) + to_fmpq(d2))
    xi2, psi2 = _printed(d2, p2, entry)
    R2 = radii[1]
    tf = mft.trace([[float(to_fmpq(R2)), 0.0, float(z2)]])
    t2 = _traced_x_image(ex2, R2, z2, float(tf.mirror_points[0, 0]))
    m2 = model.value(_ball(R2), arb(0), arb(z2), xi2, psi2)
    sign_ok = t2["bracketed"] and bool(t2["image"] > 0) and bool(m2 < 0)
    out["sign_reading"] = {"mirror": {"d": d2, "d_fv_as_p": p2}, "z0": str(z2), "world_point": [R2, "0", str(z2)],
                           "printed_xi_plus_psi": (xi2 + psi2).str(12), "traced_x_bar": t2["image"].str(12),
                           "model_x_bar": m2.str(12), "t_bracket": t2["t_bracket"], "decided": sign_ok}
    out["decided"] = bool(lit_ok and sign_ok)
    out["seconds"] = time.perf_counter() - t0
    out["record"] = certificate_record(
        "ray-trace-witness", "witness",
        "the printed hyperbolic entry does not reproduce the ray-traced mirror up to a positive scale, under either reading "
        "of d_fv (image ratio of two points; the image's sign), Arb enclosures of the law-of-reflection root and of the model",
        {"literal (d, v)": list(literal), "sign (d, p)": list(sign), "height": height, "radii": list(radii)},
        "proven" if out["decided"] else "undecided", boxes=0, seconds=out["seconds"],
        witness={"ratio_traced": ratio_t.str(10), "ratio_model": ratio_m.str(10),
                 "traced_x_bar": t2["image"].str(10), "model_x_bar": m2.str(10)})
    return out
