"""The symbols shared by every derivation, with the assumptions the paper makes on them.

``Ve`` is the evader's maximum speed ``V_e^max`` of the game being derived (Section 5
substitutes a lower speed for it to build ``P(V_e)``).
"""
import sympy as sp

# game parameters (Section 3): all lengths and speeds positive
l, b, Vp, Ve = sp.symbols("l b V_p V_e", positive=True)
rho_v, rho_d = sp.symbols("rho_v rho_d", positive=True)

# states, controls, costate
x, y = sp.symbols("x y", real=True)
r = sp.symbols("r", nonnegative=True)
phi, s = sp.symbols("phi s", real=True)
tau = sp.symbols("tau", nonnegative=True)
t = sp.symbols("t", real=True)
u1, u2, v2, omega, nu = sp.symbols("u_1 u_2 v_2 omega nu", real=True)
v1 = sp.symbols("v_1", nonnegative=True)
Vx, Vy = sp.symbols("V_x V_y", real=True)
rho = sp.symbols("rho", positive=True)

# camera (Section 6): xi in [0, 1], the plane z = z0 below the mirror focus
xi, psi = sp.symbols("xi psi", real=True)
z0 = sp.symbols("z_0", negative=True)
d, d_fv = sp.symbols("d d_fv", positive=True)

#: substitutions Ve -> rho_v Vp and b -> rho_d l (Eqs. (3)-(4))
RATIOS = {Ve: rho_v * Vp, b: rho_d * l}

#: a rational parametrization of rho_v in (0, 1): rho_v = w(w+2)/(w^2+2w+2), w > 0, with
#: sqrt(1 - rho_v^2) = 2(w+1)/(w^2+2w+2); it turns conditions on S = acos(rho_v) into rational ones
w_par = sp.Symbol("w", positive=True)
RHO_V_OF_W = w_par * (w_par + 2) / (w_par**2 + 2 * w_par + 2)
SQRT_1_MINUS_RHO_V2_OF_W = 2 * (w_par + 1) / (w_par**2 + 2 * w_par + 2)


def factor_radicands(expr):
    """Factor the radicand of every square root (so ``sqrt(w^2 + 2w + 1)`` becomes ``w + 1`` for ``w > 0``)."""
    return sp.sympify(expr).replace(lambda a: a.is_Pow and a.exp == sp.S.Half,
                                    lambda a: sp.sqrt(sp.factor(a.base)))
