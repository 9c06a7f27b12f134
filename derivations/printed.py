"""The paper's formulas exactly as printed — the one place they are transcribed.

Every function returns SymPy expressions built from :mod:`derivations.symbols`, copied
from the text (``shared/paper/000_05237a4fb120ed0a.txt``) *including* its misprints;
:mod:`derivations.compare` holds each one against what the toolkit derives. The
docstring of each gives the location and the printed LaTeX.
"""
from __future__ import annotations

import sympy as sp

from derivations.symbols import Ve, Vp, Vx, Vy, b, d, d_fv, l, phi, psi, r, rho_d, rho_v, s, tau, u1, u2, v1, v2, x, xi, y, z0

__all__ = [
    "eq1", "eq2", "eq3_eq4", "eq8", "eq9", "eq10", "eq11", "eqA1", "y_c_lemma5", "y_c_lemma1",
    "usable_part_angle", "s_c_section5", "s_c_lemma4", "tau_c_lemma4", "tau_s_lemma6", "tau_s_lemma4",
    "barrier_meets_y_axis_lemma7", "capture_everywhere_theorem4", "quartic_A2", "barrier_radius_A3",
    "projection_sec61", "pi_omega_sec61", "prop3_rbar", "prop3_proof_ybar", "lemma3_g", "lemma3_dg",
    "lemma3_final_condition", "theorem3_g", "mirror_table", "rho_v_prime",
]

rho_v_prime = sp.Symbol("rho_v'", positive=True)


def eq1():
    """Eq. (1): ``xdot = ((u2-u1)/(2b)) y + v1 sin v2``, ``ydot = -((u2-u1)/(2b)) x - (u1+u2)/2 + v1 cos v2``."""
    return ((u2 - u1) / (2 * b) * y + v1 * sp.sin(v2),
            -(u2 - u1) / (2 * b) * x - (u1 + u2) / 2 + v1 * sp.cos(v2))


def eq2():
    """Eq. (2): ``omega = (u2-u1)/(2b)``, ``nu = (u1+u2)/2``, ``|omega^max| <= (Vp_max - |nu|)/b``.

    Returns ``(omega, nu, bound)`` where ``bound`` is the right side of the inequality.
    """
    nu = (u1 + u2) / 2
    return (u2 - u1) / (2 * b), nu, (Vp - sp.Abs(nu)) / b


def eq3_eq4():
    """Eqs. (3)-(4): ``rho_v = Ve_max / Vp_max``, ``rho_d = b / l``."""
    return Ve / Vp, b / l


def eq8():
    """Eq. (8): ``v1* = Ve_max``, ``sin v2* = V_x/rho``, ``cos v2* = V_y/rho``, ``rho = sqrt(V_x^2 + V_y^2)``."""
    rho = sp.sqrt(Vx**2 + Vy**2)
    return Ve, Vx / rho, Vy / rho


def eq9():
    """Eq. (9): ``x(s) = l sin s - b rho_v cos s``, ``y(s) = b cot s + l cos s - b rho_v cos^2 s / sin s``."""
    return (l * sp.sin(s) - b * rho_v * sp.cos(s),
            b * sp.cot(s) + l * sp.cos(s) - b * rho_v * sp.cos(s) ** 2 / sp.sin(s))


def eq10():
    """Eq. (10): Eq. (9) with ``rho_v'`` (the partition of the lower speed)."""
    return (l * sp.sin(s) - b * rho_v_prime * sp.cos(s),
            b * sp.cot(s) + l * sp.cos(s) - b * rho_v_prime * sp.cos(s) ** 2 / sp.sin(s))


def eq11():
    """Eq. (11): ``x(tau) = -tau Ve sin s + l sin s``, ``y(tau) = -tau Ve cos s + tau Vp + l cos s``."""
    return (-tau * Ve * sp.sin(s) + l * sp.sin(s), -tau * Ve * sp.cos(s) + tau * Vp + l * sp.cos(s))


def eqA1(sign: int = +1):
    """Eq. (A.1): ``x(tau) = -tau Ve sin s + l sin s``, ``y(tau) = tau(-Ve cos s +- Vp) + l cos s``."""
    return (-tau * Ve * sp.sin(s) + l * sp.sin(s), tau * (-Ve * sp.cos(s) + sign * Vp) + l * sp.cos(s))


def y_c_lemma5():
    """Lemma 5 and Sec. 4.2: ``y_c = l / rho_v``."""
    return l / (Ve / Vp)


def y_c_lemma1():
    """Proof of Lemma 1, step b): ``y_c = l Vp_max / Ve``."""
    return l * Vp / Ve


def usable_part_angle():
    """Sec. 4.2 and Lemma 7: ``S = cos^{-1}(rho_v)``."""
    return sp.acos(Ve / Vp)


def s_c_section5():
    """Sec. 5 (after Eq. (10)) and Lemma 8: ``s_c = tan^{-1}(rho_d rho_v)``."""
    return sp.atan(rho_d * rho_v)


def s_c_lemma4():
    """Proof of Lemma 4: ``tan^{-1}(rho_v, rho_d)`` — a two-argument arctangent as printed."""
    return sp.atan2(rho_v, rho_d)


def tau_c_lemma4():
    """Proof of Lemma 4: ``tau_c = l / Ve_max``."""
    return l / Ve


def tau_s_lemma6():
    """Lemma 6: ``tau_s = |b cos s / (Vp_max sin s)|``."""
    return sp.Abs(b * sp.cos(s) / (Vp * sp.sin(s)))


def tau_s_lemma4():
    """Proof of Lemma 4: ``tau_s = b cos s / (Vp_max sin s)``."""
    return b * sp.cos(s) / (Vp * sp.sin(s))


def barrier_meets_y_axis_lemma7():
    """Lemma 7: the barrier meets the y-axis iff ``rho_v >= |tan S| / rho_d``."""
    return sp.Ge(rho_v, sp.Abs(sp.tan(sp.acos(rho_v))) / rho_d)


def capture_everywhere_theorem4():
    """Theorem 4: capture from any configuration iff ``rho_v < |tan S| / rho_d``."""
    return sp.Lt(rho_v, sp.Abs(sp.tan(sp.acos(rho_v))) / rho_d)


def quartic_A2():
    """Eq. (A.2), the right side of ``0 = ...`` in polar coordinates ``(r, phi)``."""
    sn, cs = sp.sin(phi), sp.cos(phi)
    return (r**4 * sn**2 * cs**2 + r**4 * sn**4 + 2 * b * r**3 * sn**3
            + b**2 * r**2 * sn**2 - rho_v**2 * b**2 * r**2 * cs**2 + 2 * rho_v * b * l * r**2 * sn * cs
            + 2 * rho_v * b**2 * l * r * cs - l**2 * r**2 * sn**2 - 2 * b * l**2 * r * sn - l**2 * b**2)


def barrier_radius_A3():
    """Eq. (A.3): ``r_B = Vp l sin S / (Vp sin phi - Ve sin(phi - S))`` with ``S = acos(rho_v)``."""
    S = sp.acos(Ve / Vp)
    return Vp * l * sp.sin(S) / (Vp * sp.sin(phi) - Ve * sp.sin(phi - S))


def pi_omega_sec61(xs, ys, zs):
    """Sec. 6.1: ``pi_Omega(s) = (x'(xi+psi)/(xi-z'), y'(xi+psi)/(xi-z'), -psi)`` for a sphere point."""
    return (xs * (xi + psi) / (xi - zs), ys * (xi + psi) / (xi - zs), -psi)


def projection_sec61(px, py, pz):
    """Sec. 6.1: ``x_bar = x(xi+psi)/(xi||p|| - z)``, ``y_bar = y(xi+psi)/(xi||p|| - z)``, ``z_bar = -psi``."""
    n = sp.sqrt(px**2 + py**2 + pz**2)
    return (px * (xi + psi) / (xi * n - pz), py * (xi + psi) / (xi * n - pz), -psi)


def prop3_rbar():
    """Proposition 3: ``r_bar = r(xi+psi)/(xi sqrt(r^2+z0^2) - z0)`` (and ``phi_bar = phi``)."""
    return r * (xi + psi) / (xi * sp.sqrt(r**2 + z0**2) - z0)


def prop3_proof_ybar():
    """Proof of Proposition 3, second component as printed: ``y(xi+psi)/(xi sqrt(x^2+y^2+z0^2-z0))``."""
    return y * (xi + psi) / (xi * sp.sqrt(x**2 + y**2 + z0**2 - z0))


def lemma3_g():
    """Lemma 3: ``g(r) = r(xi+psi)/(xi sqrt(r^2+z0^2) - z0)``."""
    return r * (xi + psi) / (xi * sp.sqrt(r**2 + z0**2) - z0)


def lemma3_dg():
    """Proof of Lemma 3: ``g'(r) = (xi+psi)(xi sqrt(r^2+z0^2) - z0 - r^2 xi (r^2+z0^2)^{-1/2}) / (xi sqrt(r^2+z0^2) - z0)^2``."""
    q = sp.sqrt(r**2 + z0**2)
    return (xi + psi) * (xi * q - z0 - r**2 * xi / q) / (xi * q - z0) ** 2


def lemma3_final_condition():
    """Proof of Lemma 3, last step: ``dg/dr > 0`` iff ``xi z0^2 - z0 (r^2+z0^2)^{1/2} > 0``."""
    return xi * z0**2 - z0 * sp.sqrt(r**2 + z0**2)


def theorem3_g():
    """Theorem 3, last line: ``g(r) = r(xi+psi)/(xi sqrt(r^2+z0^2-z0))`` "is the function in Lemma 3"."""
    return r * (xi + psi) / (xi * sp.sqrt(r**2 + z0**2 - z0))


def mirror_table():
    """Sec. 6.1 table: parabolic ``(1, 2 d_fv - 1)``; hyperbolic ``(d/sqrt(d^2+4d_fv^2), d(1-2d_fv)/sqrt(d^2+4d_fv^2))``."""
    q = sp.sqrt(d**2 + 4 * d_fv**2)
    return {"parabolic": (sp.Integer(1), 2 * d_fv - 1), "hyperbolic": (d / q, d * (1 - 2 * d_fv) / q)}
