"""The mirror symmetries of Eq. (1) as checks (issue 27, item 4): of a value, its gradient and the players' controls.

Eq. (1) (``derivations.model.reduced_kinematics``, wheel speeds ``u1, u2``, evader speed ``v1`` and heading ``v2``)::

    xdot = v1 sin v2 + (u2 - u1) y / (2 b)
    ydot = v1 cos v2 - (u1 + u2) / 2 + (u1 - u2) x / (2 b)

* ``x -> -x``: with ``x' = -x``, ``u1' = u2``, ``u2' = u1``, ``sin v2' = -sin v2``, ``cos v2' = cos v2`` the equations
  hold for the primed quantities (``x'dot = -xdot``, ``ydot`` unchanged, term by term). The control square and the
  evader's disc are invariant under these maps and the capture disc under ``x -> -x``, so the value is even in ``x``:
  ``V(-x, y) = V(x, y)``, ``V_x(-x, y) = -V_x(x, y)``, ``V_y(-x, y) = V_y(x, y)``; the pursuer's wheels swap,
  ``u1(-x, y) = u2(x, y)`` (the rotation sense reverses), and the evader's heading mirrors:
  ``sin v2(-x, y) = -sin v2(x, y)``, ``cos v2(-x, y) = cos v2(x, y)``.
* ``y -> -y``: with ``y' = -y``, ``u1' = -u1``, ``u2' = -u2`` (the pursuer drives backward and the rotation sense
  reverses: ``nu' = -nu``, ``omega' = -omega``), ``sin v2' = sin v2``, ``cos v2' = -cos v2`` (``v2' = pi - v2``):
  ``xdot`` is unchanged and ``y'dot = -ydot`` term by term. So ``V(x, -y) = V(x, y)``, ``V_x`` even, ``V_y`` odd,
  ``u_i(x, -y) = -u_i(x, y)``, ``sin v2`` even, ``cos v2`` odd.

:func:`mirror_violations` evaluates a function of the state at sampled states and at their mirror images and returns,
per mirror and relation, the largest violation and the state where it occurs.
"""
from __future__ import annotations

from typing import Callable, Mapping

import numpy as np

__all__ = ["RELATIONS", "MIRROR_STATES", "MIRROR_TOL", "difference", "mirror_states", "mirror_violations",
           "controls_mirror", "worst"]

#: per mirror: the state map and, per quantity, ``(the quantity at the mirror image, the factor)``: the relation is
#: ``Q'(mirror(q)) = factor * Q(q)`` with ``Q'`` the named quantity
RELATIONS: dict[str, tuple[tuple[float, float], dict[str, tuple[str, float]]]] = {
    "x -> -x": ((-1.0, 1.0), {"V": ("V", 1.0), "Vx": ("Vx", -1.0), "Vy": ("Vy", 1.0),
                              "u1": ("u2", 1.0), "u2": ("u1", 1.0), "sin_v2": ("sin_v2", -1.0),
                              "cos_v2": ("cos_v2", 1.0)}),
    "y -> -y": ((1.0, -1.0), {"V": ("V", 1.0), "Vx": ("Vx", 1.0), "Vy": ("Vy", -1.0),
                              "u1": ("u1", -1.0), "u2": ("u2", -1.0), "sin_v2": ("sin_v2", 1.0),
                              "cos_v2": ("cos_v2", -1.0)}),
}


def difference(a: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(|a - c|, both nan)``: ``inf`` where exactly one is ``nan`` or the two differ by an infinity, ``0`` where
    both are the same infinity (a state not reached on either side)."""
    a, c = np.asarray(a, float), np.asarray(c, float)
    both = np.isnan(a) & np.isnan(c)
    with np.errstate(invalid="ignore"):
        d = np.where(np.isnan(a) | np.isnan(c), np.inf, np.abs(a - c))
    d = np.where(np.isinf(a) & np.isinf(c) & (np.sign(a) == np.sign(c)), 0.0, np.where(np.isnan(d), np.inf, d))
    return d, both


def mirror_violations(evaluate: Callable[[np.ndarray, np.ndarray], Mapping[str, np.ndarray]], x, y,
                      mirrors=tuple(RELATIONS)) -> dict[str, dict[str, dict]]:
    """Check the mirror relations of :data:`RELATIONS` of ``evaluate`` (states -> ``{quantity: array}``, any of
    ``V, Vx, Vy, u1, u2, sin_v2, cos_v2``) at the states ``(x, y)``.

    For each mirror and each quantity ``Q`` that ``evaluate`` returns: the violation at a state is
    ``|Q'(mirror(q)) - factor Q(q)|``; states where both sides are ``nan`` (no value: captured, unresolved, a
    not-reached node) are left out and counted in ``"both_nan"``; ``nan`` on one side only is an infinite violation.
    Returns ``{mirror: {relation: {"max", "n", "both_nan", "x", "y"}}}`` (``x, y``: the worst state; ``max`` is
    ``0.0`` over an empty comparison, with ``n = 0``).
    """
    x, y = np.broadcast_arrays(np.asarray(x, float).ravel(), np.asarray(y, float).ravel())
    here = {k: np.asarray(v, float).ravel() for k, v in evaluate(x, y).items()}
    out: dict[str, dict[str, dict]] = {}
    for mirror in mirrors:
        (sx, sy), rel = RELATIONS[mirror]
        there = {k: np.asarray(v, float).ravel() for k, v in evaluate(sx * x, sy * y).items()}
        res = {}
        for q, (q_img, factor) in rel.items():
            if q not in here or q_img not in there:
                continue
            d, both = difference(there[q_img], factor * here[q])
            d = d[~both]
            i = int(np.argmax(d)) if d.size else None
            xs, ys = x[~both], y[~both]
            res[f"{q_img}(mirror) = {'' if factor > 0 else '-'}{q}"] = {
                "max": float(d[i]) if i is not None else 0.0, "n": int(d.size), "both_nan": int(both.sum()),
                "x": float(xs[i]) if i is not None else None, "y": float(ys[i]) if i is not None else None}
        out[mirror] = res
    return out


def worst(result: Mapping[str, Mapping[str, Mapping]], names=None) -> tuple[float, str | None]:
    """The largest violation in a :func:`mirror_violations` result (over the relations whose quantity names start
    with one of ``names``, all by default) and ``"mirror: relation"`` where it occurs."""
    best, where = 0.0, None
    for mirror, rels in result.items():
        for rel, r in rels.items():
            if names is not None and not any(rel.startswith(n + "(") for n in names):
                continue
            if where is None or r["max"] > best:
                best, where = r["max"], f"{mirror}: {rel}"
    return best, where


#: the mirror method's states: this many in the quarter ``[0, 4 l] x [0, 6 l]``, a third of them within ``0.05 l`` of the
#: y-axis (where the costate's x-component changes sign) and a third within ``0.05 l`` of the x-axis (the DS)
MIRROR_STATES = 300

#: the mirror method's tolerance on each relation, relative to ``1 + |Q|``: the synthesis and the partition work on
#: ``(|x|, |y|)`` and restore the signs (``abs`` and a sign flip are exact in floating point), so the relations hold
#: exactly and any violation is a fault, not round-off
MIRROR_TOL = 1e-12


def mirror_states(l: float, seed: int, n: int = MIRROR_STATES) -> tuple[np.ndarray, np.ndarray]:
    """``n`` seeded states in the first quadrant's ``[0, 4 l] x [0, 6 l]`` (none on the axes), a third near each axis."""
    rng = np.random.default_rng(seed + 27)
    k = n // 3
    x = np.concatenate([rng.uniform(1e-6, 4, n - 2 * k), rng.uniform(1e-6, 0.05, k), rng.uniform(1e-6, 4, k)]) * l
    y = np.concatenate([rng.uniform(1e-6, 6, n - 2 * k), rng.uniform(1e-6, 6, k), rng.uniform(1e-6, 0.05, k)]) * l
    return x, y


def controls_mirror(controls: Callable, x, y) -> dict[str, dict[str, dict]]:
    """:func:`mirror_violations` of a pursuer's feedback ``controls(x, y) -> (u1, u2)``: its wheels swap under
    ``x -> -x`` and change sign under ``y -> -y`` (Eq. (1)); ``nan`` on both sides (inside the capture disc) is left
    out."""
    def evaluate(x, y):
        u1, u2 = controls(x, y)
        return {"u1": u1, "u2": u2}
    return mirror_violations(evaluate, x, y)
