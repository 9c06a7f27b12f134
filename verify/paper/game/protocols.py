"""What the closed-loop simulator calls: the pursuer, the evader and the evader's speed schedule, as protocols.

:func:`verify.paper.game.play.simulate` (and :func:`verify.paper.game.play.play_sampled`) know a player
only through the small interfaces below; any object with these methods plays (structural typing,
nothing to inherit). Every call is made on a batch of states: ``x, y`` are arrays of one shape
(``(m,)`` in general, ``(m, K)`` for a segment's samples in the schedule's calls), and everything
returned has that shape. Reduced states are Eq. (1)'s frame: ``x`` along the pursuer's ``e_x``,
``y`` along its heading ``e_y``; world directions are unit vectors of the realistic space.

* :class:`Pursuer`: ``controls(x, y, t=None, speed=None) -> (u1, u2)``, the wheel speeds; ``nan``
  where the law gives no control (inside the capture disc), which ends that game as ``undefined``.
* :class:`Evader`: ``schedule`` (a :class:`SpeedSchedule`, the evader's maximum speed over time),
  ``heading(x, y, theta, t, speed, games=None) -> (wx, wy)`` (the world direction of its run) and
  ``branch(x, y, t, speed, games=None) -> codes`` (which smooth branch of its feedback a state is on; the
  simulator ends a segment where it changes, and otherwise holds the heading of a segment's start
  only where it does not turn along the segment).
* :class:`SpeedSchedule`: ``Ve(t)``, its integral in closed form, its jump times.

Every method must be a function of its arguments only (no memory): the simulator evaluates the
players at trial states during its event search, evaluates several trial states in one call, and
reuses a heading it evaluated ahead where the inputs are the same to the bit. (A law with memory,
such as the hysteresis image pursuer, runs in the engine's sampled-data mode instead, as a
:class:`verify.paper.game.play.HoldPursuer` that receives its previous controls.)

The two kinds of evader differ by how they realize ``heading``, not by a flag:
:class:`FeedbackEvader` (a base class) rotates a reduced-frame feedback ``direction_at(x, y, t,
speed) -> (sin v2, cos v2)`` into the world with the pursuer's heading ``theta``;
:class:`OpenLoopEvader` runs a world direction fixed in advance, ``world_heading(t)``, whatever the
state (its ``branch`` is constant). :func:`require` checks an object against a protocol and says what
is missing.
"""
from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

__all__ = ["SpeedSchedule", "Pursuer", "Evader", "FeedbackEvader", "OpenLoopEvader", "require"]


@runtime_checkable
class SpeedSchedule(Protocol):
    """The evader's instantaneous maximum speed ``Ve(t)`` (see :mod:`verify.paper.game.strategies` for the schedules).

    Attributes
    ----------
    max_speed : float
        The largest speed taken (the simulator rejects a schedule above ``Ve_max``).
    piecewise_constant : bool
        Constant between the jump times of :meth:`next_change` (then a segment at constant speed has
        linear relative motion where the pursuer goes straight or rotates, and capture is located in
        closed form).
    """

    max_speed: float
    piecewise_constant: bool

    def __call__(self, t) -> np.ndarray:
        """The speed at times ``t`` (any shape; the result has that shape)."""

    def distance(self, t0, tau) -> np.ndarray:
        """``int_{t0}^{t0 + tau} Ve`` in closed form (``t0``, ``tau`` broadcastable; ``tau`` never crosses a jump)."""

    def next_change(self, t) -> np.ndarray:
        """The first jump time strictly after ``t`` (``inf``: none), shape of ``t``."""


@runtime_checkable
class Pursuer(Protocol):
    """A pursuer feedback on reduced states (``PartitionStrategy``, the image-based pursuers, ...)."""

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """The wheel speeds ``(u1, u2)`` at states ``(x, y)``.

        Parameters
        ----------
        x, y : ndarray, shape ``(m,)``
            Reduced states.
        t : ndarray, shape ``(m,)``, optional
            Times.
        speed : ndarray, shape ``(m,)``, optional
            The evader's current maximum speed (its schedule at ``t``), for laws that use it
            (``Pi_P(Ve(t))``).

        Returns
        -------
        u1, u2 : ndarray, shape ``(m,)``
            ``|u_i| <= Vp_max``; ``nan`` where the law has no control.
        """


@runtime_checkable
class Evader(Protocol):
    """An evader: a speed schedule and the world direction of its run at a batch of states.

    Attributes
    ----------
    schedule : SpeedSchedule
        The speed it runs at (the simulator may be given another one per group of games).
    """

    schedule: SpeedSchedule

    def heading(self, x, y, theta, t, speed, games=None) -> tuple[np.ndarray, np.ndarray]:
        """The unit world direction ``(wx, wy)`` of the run.

        Parameters
        ----------
        x, y : ndarray, shape ``(m,)``
            Reduced states.
        theta : ndarray, shape ``(m,)``
            The pursuer's heading (world angle of ``e_y``).
        t, speed : ndarray, shape ``(m,)``
            Times and the schedule's speed at them.
        games : ndarray of int, shape ``(m,)``, optional
            Which game (index in the batch of starts the evader was given) each state belongs to, for an
            evader that holds per-game data (one straight line per game); the others ignore it.

        Returns
        -------
        wx, wy : ndarray, shape ``(m,)``
            ``nan`` where the strategy is undefined (that game ends as ``undefined``).
        """

    def branch(self, x, y, t, speed, games=None) -> np.ndarray:
        """Integer codes of the feedback's smooth branch at states ``(x, y)`` (shape ``(m,)``; arguments as for
        :meth:`heading`); constant for an open-loop evader. The heading is smooth in the state while the code
        is unchanged."""


class FeedbackEvader:
    """Base of evaders given as a feedback in the reduced frame: implement :meth:`direction_at` and :meth:`branch`.

    :meth:`heading` turns ``(sin v2, cos v2)`` (``v2`` clockwise from the pursuer's heading) into the
    world direction ``sin v2 e_x + cos v2 e_y`` with ``e_x = (sin theta, -cos theta)``,
    ``e_y = (cos theta, sin theta)``.
    """

    def direction_at(self, x, y, t, speed) -> tuple[np.ndarray, np.ndarray]:
        """``(sin v2, cos v2)`` at states ``(x, y)``, times ``t`` and the evader's current speed ``speed`` (shape ``(m,)``);
        ``nan`` where undefined."""
        raise NotImplementedError(f"{type(self).__name__}.direction_at: a FeedbackEvader must define it")

    def heading(self, x, y, theta, t, speed, games=None) -> tuple[np.ndarray, np.ndarray]:
        """The world direction of :meth:`direction_at` (see :meth:`Evader.heading`)."""
        sx, cy = self.direction_at(x, y, t, speed)
        c, s = np.cos(theta), np.sin(theta)
        return sx * s + cy * c, sx * -c + cy * s


class OpenLoopEvader:
    """Base of evaders whose run is fixed in advance (given controls): implement :meth:`world_heading`.

    The state does not enter; :meth:`heading` broadcasts ``world_heading(t, games)`` to the batch and
    :meth:`branch` is ``0`` everywhere.
    """

    def world_heading(self, t, games=None) -> tuple[np.ndarray, np.ndarray]:
        """The unit world direction ``(wx, wy)`` at times ``t`` (shape of ``t``) of games ``games`` (see
        :meth:`Evader.heading`)."""
        raise NotImplementedError(f"{type(self).__name__}.world_heading: an OpenLoopEvader must define it")

    def heading(self, x, y, theta, t, speed, games=None) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`world_heading` at ``t``, whatever the state (see :meth:`Evader.heading`)."""
        wx, wy = self.world_heading(np.broadcast_to(np.asarray(t, float), np.shape(x)), games)
        return np.broadcast_to(wx, np.shape(x)).astype(float), np.broadcast_to(wy, np.shape(x)).astype(float)

    def branch(self, x, y, t, speed, games=None) -> np.ndarray:
        """One branch: an open-loop run has no feedback to change."""
        return np.zeros(np.shape(x), np.int64)


_MEMBERS = {
    SpeedSchedule: ("__call__", "distance", "next_change", "max_speed", "piecewise_constant"),
    Pursuer: ("controls",),
    Evader: ("schedule", "heading", "branch"),
}


def require(obj, protocol, role: str):
    """Return ``obj`` if it implements ``protocol`` (one of this module's), else raise ``TypeError`` naming ``role``
    and the missing members."""
    missing = [m for m in _MEMBERS[protocol] if not hasattr(obj, m)]
    missing += [m for m in _MEMBERS[protocol] if m in ("controls", "heading", "branch", "distance", "next_change")
                and m not in missing and not callable(getattr(obj, m))]
    if missing:
        hint = ""
        if protocol is Evader and hasattr(obj, "direction") and "heading" in missing:
            hint = (" (an evader with only a reduced-frame direction(x, y, t) can subclass FeedbackEvader and define "
                    "direction_at(x, y, t, speed))")
        raise TypeError(f"{role}: {type(obj).__name__} does not implement the {protocol.__name__} protocol of "
                        f"verify.paper.game.protocols: missing {', '.join(missing)}{hint}")
    return obj
