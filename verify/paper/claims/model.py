"""Section 3 checks: ``eq-1`` and ``eq-2``."""
from __future__ import annotations

import sympy as sp

from derivations import printed
from derivations.compare import compare
from derivations.model import reduced_kinematics, wheel_map
from derivations.symbols import Vp, b, nu, omega
from verify.core import Context, Outcome, Status, check
from verify.paper.claims._common import add_comparisons, facts_method, identity_method, is_zero, tex
from verify.paper.claims._spec import SEC3, claim


claim("eq-1", "Reduced-space kinematics", "Eq. (1)",
      "The reduced-space kinematics follow from the DDR's unicycle kinematics and an evader "
      "moving at speed v1 in direction v2, written in the robot's frame.",
      SEC3, methods=("sympy-derivation",), expected=Status.CERTIFIED,
      expect="sympy-derivation=certified")


@check("eq-1")
def eq_1(ctx: Context) -> Outcome:
    """Derive Eq. (1) from unicycle kinematics in the rotating frame and compare with the printed one."""
    out = Outcome()
    k = reduced_kinematics()
    px, py = printed.eq1()
    cmps = add_comparisons(out, [
        compare("xdot", px, k.xdot, location="Eq. (1)", kind_if_different="false",
                detail="Eq. (1), first line, against the kinematics derived in the robot frame"),
        compare("ydot", py, k.ydot, location="Eq. (1)", kind_if_different="false",
                detail="Eq. (1), second line, against the kinematics derived in the robot frame"),
    ])
    identity_method(out, "sympy-derivation", cmps, "Eq. (1) from d/dt of (E-P).e_x, (E-P).e_y")
    out.evidence["conventions"] = ("y-axis along the heading, x-axis to the robot's right; v2 clockwise from "
                                   "the heading; u1 left wheel, u2 right wheel; omega counter-clockwise")
    out.derive(r"\dot x \;(\omega,\nu)", tex(k.xdot_unicycle))
    out.derive(r"\dot y \;(\omega,\nu)", tex(k.ydot_unicycle))
    out.derive(r"\dot x", tex(k.xdot))
    out.derive(r"\dot y", tex(k.ydot))
    return out


claim("eq-2", "Wheel speeds to (nu, omega) and the turn-rate bound", "Eq. (2)",
      "omega = (u2-u1)/(2b), nu = (u1+u2)/2, and |omega| <= (Vp_max - |nu|)/b for u1, u2 in "
      "[-Vp_max, Vp_max]; the bound is tight.",
      SEC3, methods=("sympy-derivation", "exact-polytope-image"), expected=Status.CERTIFIED,
      expect="sympy-derivation=certified exact-polytope-image=certified")


@check("eq-2")
def eq_2(ctx: Context) -> Outcome:
    """Derive Eq. (2) and prove the turn-rate bound and its tightness from the image of the control square."""
    out = Outcome()
    W = wheel_map()
    p_om, p_nu, _ = printed.eq2()
    cmps = add_comparisons(out, [
        compare("omega", p_om, W.omega, location="Eq. (2)", kind_if_different="false", detail="Eq. (2), first line"),
        compare("nu", p_nu, W.nu, location="Eq. (2)", kind_if_different="false", detail="Eq. (2), second line"),
    ])
    identity_method(out, "sympy-derivation", cmps, "Eq. (2) from the wheel velocities of Section 3")
    # the image of the square is the convex hull of the vertex images (the map is invertible)
    det = sp.simplify(W.matrix.det())
    diamond = {(Vp, 0), (-Vp, 0), (0, Vp / b), (0, -Vp / b)}
    images = set(W.vertex_images)
    on_boundary = [sp.simplify(sp.Abs(n) + b * sp.Abs(o) - Vp) for n, o in W.vertex_images]
    # inverse map: a point with |nu| + b|omega| = Vp is reached by wheel speeds nu -/+ b omega in the square
    u_of = W.matrix.inv() * sp.Matrix([nu, omega])
    inv_ok = [sp.simplify(u_of[0] - (nu - b * omega)), sp.simplify(u_of[1] - (nu + b * omega))]
    facts = {
        "the map (u1,u2) -> (nu,omega) is invertible (det = 1/(2b) != 0)": True if det != 0 and sp.simplify(det - 1 / (2 * b)) == 0 else None,
        "the square's vertices map onto the diamond |nu| + b|omega| = Vp's vertices (+-Vp, 0), (0, +-Vp/b)": True if images == diamond else None,
        "each vertex image satisfies |nu| + b|omega| = Vp": True if all(v == 0 for v in on_boundary) else None,
        "inverse: u1 = nu - b omega, u2 = nu + b omega": is_zero(inv_ok[0]) and is_zero(inv_ok[1]),
    }
    facts_method(out, "exact-polytope-image", facts,
                 "image of the control square = {|nu| + b|omega| <= Vp}: the bound holds and every boundary point is attained")
    out.erratum(
        kind="notation", location="Eq. (2), third line",
        printed="|omega^max| <= (Vp_max - |nu|)/b", derived="|omega| <= omega_max(nu) = (Vp_max - |nu|)/b, with equality attained",
        printed_latex=r"|\omega^{\max}| \le \frac{1}{b}(V_p^{\max} - |\nu|)",
        derived_latex=r"|\omega| \le \omega^{\max}(\nu) = \frac{1}{b}(V_p^{\max} - |\nu|)",
        detail=("the printed inequality bounds the bound itself; what holds (and is tight) is |omega| <= (Vp - |nu|)/b. "
                "The citation '[2,?]' beside it is unresolved in the text."),
    )
    out.evidence["vertex_images"] = [[str(a), str(c)] for a, c in W.vertex_images]
    out.derive(r"(\nu,\omega)^T = M (u_1,u_2)^T,\; M", tex(W.matrix))
    out.derive(r"\text{vertex images}", r",\;".join(f"({tex(a)}, {tex(c)})" for a, c in W.vertex_images))
    out.derive(r"|\omega| \le", tex(W.bound))
    return out
