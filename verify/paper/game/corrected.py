"""The corrected synthesis (issue 29): the paper's construction with the universal surface replaced by the tracking
surface of :mod:`derivations.tracking`.

The paper's synthesis (:class:`~verify.paper.game.synthesis.Synthesis`) is right in Regions I and II and wrong on the
US and in Region III (finding synthesis-off-axis). What changes:

* **The y-axis beyond y_c** is a universal surface on which the pursuer *tracks* (turns at ``omega = -e_x / y`` to
  keep the evader on its heading and drives at ``Vp - b |omega|``) and the evader heads ``atan(b / y)`` off the axis;
  the value there is ``U(y)`` (:func:`~verify.paper.game.tracking.axis_upper_bound`), with slope
  ``C(y) = 1 / (Vp - V sqrt(1 + b^2/y^2))`` instead of ``1 / (Vp - V)``. ``U`` is proven an upper bound; that it is
  the value rests on the corner condition (a convex kink whose subdifferential passes the supersolution test with
  equality, :mod:`derivations.tracking`) and is checked against the HJI solution and the rigorous lower bound.
* **Region III** is built as the paper builds it, by the rotating characteristics that leave the axis (in retro-time
  the pursuer turns in place, the evader runs straight in the world), from the corrected data: start value
  ``U(q)``, costate ``(a, C(q))`` with ``a`` the root of the rotation branch's main equation
  ``1 - Vp q a / b + V sqrt(a^2 + C^2) = 0`` (the same quadratic as the paper's, at ``V_y = C(q)``).
* **The fan at (0, y_c)** spans the costate directions from the TS's to the corrected axis costate at ``y_c``.

Everything else (Regions I and II, the partition, the DS, the symmetries, the inversion) is the paper's synthesis,
inherited. Where several families reach a state the smallest value is taken, as there.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from verify.paper.game.hji import _switching_functions
from verify.paper.game.partition import Partition
from verify.paper.game.synthesis import Synthesis, ValueField, _shared
from verify.paper.game.play import reduced_evader
from verify.paper.game.strategies import PartitionStrategy
from verify.paper.game.tracking import (region3_label, straight_set, tracking_controls, tracking_feasible,
                                        tracking_heading, tracking_rate, tracking_value)
from verify.paper.params import GameParameters

__all__ = ["CorrectedSynthesis", "CorrectedPursuer", "corrected_evader"]


class CorrectedSynthesis(Synthesis):
    """``V*``: the synthesis with the tracking surface on the y-axis beyond ``y_c`` (module docstring); build with
    :meth:`from_params`. The interface is :class:`~verify.paper.game.synthesis.Synthesis`'s (``value``,
    ``classify``, ``families``); family codes are the same (2 is the tracking surface). Region III's start value and
    costate, and the fan's end (through :meth:`us_costate`), are the paper's construction's hooks."""

    @classmethod
    def from_params(cls, params: GameParameters, speed: float | None = None) -> "CorrectedSynthesis":
        """The corrected synthesis of ``P(speed)`` (default ``Ve_max``), shared per process like the paper's.

        Raises ``ValueError`` where the barrier closes (as the paper's) or where the tracking pursuer does not close
        in at ``y_c`` (``Vp <= V sqrt(1 + b^2 / y_c^2)``: the construction's hypothesis).
        """
        part = Partition.from_params(params, speed)
        if part.surfaces.barrier_closes:
            raise ValueError("the barrier closes for these parameters: the synthesis assumes capture from everywhere")
        S = part.surfaces
        if not tracking_feasible(params, S.speed):
            raise ValueError(f"speed = {S.speed}: the tracking pursuer does not close in at y_c = {S.y_c:.6g} "
                             "(Vp <= Ve sqrt(1 + b^2/y_c^2)); the corrected synthesis is not built there")
        return _shared(cls, part)

    # ----- the axis: value and costate ------------------------------------------------------------
    def axis_value(self, y) -> np.ndarray:
        """``U(y)`` on the tracking surface, ``y >= y_c``."""
        l, b, Vp, V, _, _ = self._k
        return tracking_value(l, b, Vp, V, y)

    def axis_rate(self, y) -> np.ndarray:
        """``C(y) = dU/dy`` on the tracking surface."""
        l, b, Vp, V, _, _ = self._k
        return tracking_rate(l, b, Vp, V, y)

    def us_costate(self, y0):
        """``(V_x, V_y) = (a, C(y0))`` of the rotating characteristic leaving the tracking surface at ``(0, y0)``."""
        y0 = np.asarray(y0, float)
        return self._us_tributary_qvx(y0) / y0, self.axis_rate(y0)

    def _us_tributary_qvx(self, q):
        """``q a`` with ``a`` the root of ``1 - Vp q a / b + V sqrt(a^2 + C^2) = 0`` on ``Vp q a / b >= 1``, written
        with ``e = V b / (Vp q)`` so that nothing overflows far out: ``(b / Vp)(1 + sqrt(e^2 + (V C)^2 (1 - e^2)))
        / (1 - e^2)``."""
        _, b, Vp, V, _, _ = self._k
        q = np.asarray(q, float)
        with np.errstate(over="ignore", divide="ignore"):
            e = V * b / (Vp * q)
            VC = V * self.axis_rate(q)
        return (b / Vp) * (1.0 + np.sqrt(e * e + VC * VC * (1.0 - e * e))) / (1.0 - e * e)

    def _us_tributary(self, q):
        """``(theta, rho, q sin theta)`` of Region III's characteristic from ``(0, q)``, any ``q`` up to ``inf``."""
        qVx = self._us_tributary_qvx(q)
        Vy = self.axis_rate(q)
        Vx = qVx / q
        rho = np.hypot(Vx, Vy)
        return np.arctan2(Vx, Vy), rho, qVx / rho

    def _far_state(self, u, sig, s):
        """Region III's forward map in units of ``s`` (as the paper's, with the corrected costate)."""
        _, _, _, V, _, om, _ = self._k0
        with np.errstate(over="ignore"):
            q = u * s
            th = np.arctan2(self._us_tributary_qvx(q) / q, self.axis_rate(q))
        Vs = V * sig / s
        r0, r1 = -Vs * np.sin(th), u - Vs * np.cos(th)
        D = om * sig
        c, sn = np.cos(D), np.sin(D)
        return c * r0 + sn * r1, c * r1 - sn * r0, th + D

    def _region3_start_value(self, q):
        """``U(q)``: Region III's characteristics leave the tracking surface with its value."""
        return self.axis_value(q)

    def _region3_costate(self, q):
        """``(direction, |costate|)`` of the characteristic leaving the tracking surface at ``(0, q)``: ``(a, C(q))``."""
        th, rho, _ = self._us_tributary(q)
        return th, rho

    def region3_labels(self, x, y, F: ValueField | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``(q, sigma)`` of the Region III characteristic through states ``(x, y)`` (quadrant I, ``x > 0``) read off
        ``grad V*`` alone (:mod:`derivations.tracking`): ``q`` from the invariant ``p x z = b C(q)``, ``sigma`` from the
        costate's turn ``theta(q) + Vp sigma / b`` off the axis (``theta = atan(b / q)``), so ``V* = U(q) + sigma`` is
        an independent check of the inversion. ``F`` is ``value(x, y)`` if already computed."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        F = self.value(x, y) if F is None else F
        _, b, Vp, V, _, _ = self._k
        q = region3_label(b, Vp, V, (F.Vx * y - F.Vy * x) / b)
        turn = np.mod(np.arctan2(F.Vx, F.Vy) - np.arctan2(b, q), 2 * np.pi)
        return q, b * turn / Vp

    def value(self, x, y) -> ValueField:
        """``V*``, ``grad V*`` and the family at states ``(x, y)`` (as :meth:`Synthesis.value`); on the tracking surface
        ``V* = U(|y|)`` and ``grad V* = (0, C(|y|))`` (the axis's one-sided gradients are ``(+-a, C)``)."""
        F = super().value(x, y)
        on = F.family == 2
        if not np.any(on):
            return F
        ya = np.abs(np.broadcast_to(np.asarray(y, float), F.V.shape))[on]
        V, Gy = F.V.copy(), F.Vy.copy()
        with np.errstate(over="ignore"):
            V[on] = self.axis_value(ya)
            Gy[on] = np.sign(np.broadcast_to(np.asarray(y, float), F.V.shape)[on]) * self.axis_rate(ya)
        return ValueField(V, F.Vx, Gy, F.family)



@dataclass(eq=False)
class CorrectedPursuer:
    """The corrected pursuer as a state feedback. In the straight drive's set
    (:func:`~verify.paper.game.tracking.straight_set`, proven to capture) it drives straight; elsewhere within
    ``band`` radians of bearing from its heading it tracks (:func:`~verify.paper.game.tracking.tracking_controls`;
    the exact strategy reads the evader's velocity, a state feedback follows it with this high-gain turn); beyond the
    band it plays Isaacs' minimizer on ``grad V*`` (``u_i = -Vp sign(sigma_i)``, Eq. (8): in place towards the evader
    in Regions II and III, straight in Region I, as Table 1), and the paper's ``Pi_P(V)`` where ``V*`` gives no
    gradient or a switching function vanishes. The paper's law alone stalls beside the corner ``(0, y_c)`` against an
    evader heading ``atan(b/y)`` off the axis (both sides rotate towards it), as on the US.
    A :class:`~verify.paper.game.protocols.Pursuer`."""

    params: GameParameters
    speed: float
    band: float = 0.01

    def __post_init__(self) -> None:
        if not self.band > 0:
            raise ValueError(f"band: must be > 0, got {self.band}")
        self._paper = PartitionStrategy(self.params, self.speed)
        self._synthesis = CorrectedSynthesis.from_params(self.params, self.speed)

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` at states ``(x, y)``."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        u1, u2 = self._paper.controls(x, y)
        # Isaacs' minimizer on grad V* (Eq. (8)): u_i = -Vp sign(sigma_i); the paper's law where V* gives no gradient or
        # a switching function vanishes (on the DS the family V* takes decides the side, not a draw)
        F = self._synthesis.value(x, y)
        sigma1, sigma2 = _switching_functions()
        s1, s2 = sigma1(x, y, F.Vx, F.Vy, self.params.b), sigma2(x, y, F.Vx, F.Vy, self.params.b)
        ok = np.isfinite(s1) & np.isfinite(s2) & (s1 != 0) & (s2 != 0)
        Vp = self.params.Vp_max
        u1, u2 = np.where(ok, -Vp * np.sign(s1), u1), np.where(ok, -Vp * np.sign(s2), u2)
        t1, t2 = tracking_controls(self.params, x, y, self.band)
        on = (np.abs(np.arctan2(x, y)) < self.band) & (y > 0)
        u1, u2 = np.where(on, t1, u1), np.where(on, t2, u2)
        straight = straight_set(self.params, self.speed, x, y) & (y > 0)
        Vp = self.params.Vp_max
        return np.where(straight, Vp, u1), np.where(straight, Vp, u2)

    def name(self) -> str:
        """The law, with its band."""
        return f"corrected pursuer ({self.speed:g}, tracking band {self.band:g})"


def corrected_evader(params: GameParameters, speed: float):
    """The corrected evader: along ``grad V*`` (Eq. (8) on :class:`CorrectedSynthesis`), and on the tracking surface
    at ``atan(b / y)`` off the axis (towards ``+x``), where the kink's subgradient ``p* = (b C / y, C)`` points."""
    C = CorrectedSynthesis.from_params(params, speed)

    def direction(x, y):
        F = C.value(x, y)
        sx, cy = F.evader_direction
        on = F.family == 2
        tx, ty = tracking_heading(params, x, y)
        return np.where(on, tx, sx), np.where(on, ty, cy)

    return reduced_evader(direction)
