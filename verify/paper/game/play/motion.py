"""The motion primitives both modes of the engine share: the robot frame, the reduced state, the exact arc, capture.

The game is played in the realistic space (the pursuer's pose ``(P, theta)``, the evader's position ``E``); the
reduced state is Eq. (1)'s frame, ``x = (E - P).e_x``, ``y = (E - P).e_y``, with ``e_y = (cos theta, sin theta)``
the pursuer's heading and ``e_x = (sin theta, -cos theta)``. Every game starts with the pursuer at the origin
heading along the world y-axis (``theta = pi/2``), so both spaces coincide at ``t = 0`` (:func:`world_start`).

At constant wheel speeds the pursuer drives a circular arc, in closed form (:func:`pose`); the event-driven mode
uses it between events, the sampled-data mode over each hold. The sampled mode's fixed-step option integrates
Eq. (1) in the reduced frame instead (:func:`rk4_reduced_step`). :func:`interpolated_capture` is the capture time
of a step that ends inside the disc (linear in the distance).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["frame", "reduced", "pose", "wheel_motion", "reduced_velocity", "world_start", "interpolated_capture",
           "rk4_reduced_step"]


def frame(th):
    """The robot frame at heading ``th``.

    Parameters
    ----------
    th : array_like
        The pursuer's heading (world angle of ``e_y``).

    Returns
    -------
    tuple
        ``((e_x.x, e_x.y), (e_y.x, e_y.y))``: ``e_y = (cos, sin)``, ``e_x = (sin, -cos)``.
    """
    c, s = np.cos(th), np.sin(th)
    return (s, -c), (c, s)


def reduced(Px, Py, th, Ex, Ey):
    """The reduced state ``(x, y)`` of world poses (Eq. (1)'s frame).

    Parameters
    ----------
    Px, Py, th : array_like
        The pursuer's position and heading.
    Ex, Ey : array_like
        The evader's position.

    Returns
    -------
    tuple of numpy.ndarray
        ``x = (E - P).e_x``, ``y = (E - P).e_y``.
    """
    (exx, exy), (eyx, eyy) = frame(th)
    rx, ry = Ex - Px, Ey - Py
    return rx * exx + ry * exy, rx * eyx + ry * eyy


def pose(P0x, P0y, th0, nu, om, tau):
    """The pursuer's pose after ``tau`` at constant ``(nu, omega)``: the exact arc (chord form, stable as omega -> 0).

    Parameters
    ----------
    P0x, P0y, th0 : array_like
        The start pose.
    nu, om : array_like
        Forward speed and turn rate (:func:`wheel_motion`).
    tau : array_like
        The elapsed time (broadcast against the others).

    Returns
    -------
    tuple of numpy.ndarray
        ``(Px, Py, theta)``.
    """
    th = th0 + om * tau
    chord = nu * tau * np.sinc(om * tau / (2 * math.pi))
    mid = th0 + 0.5 * om * tau
    return P0x + chord * np.cos(mid), P0y + chord * np.sin(mid), th


def wheel_motion(u1, u2, b: float):
    """Forward speed and turn rate of the wheel speeds (Eq. (2)).

    Parameters
    ----------
    u1, u2 : array_like
        The wheel speeds.
    b : float
        Half the wheel base.

    Returns
    -------
    tuple of numpy.ndarray
        ``nu = (u1 + u2) / 2``, ``omega = (u2 - u1) / (2 b)``.
    """
    return 0.5 * (u1 + u2), (u2 - u1) / (2 * b)


def reduced_velocity(x, y, nu, om, ex, ey):
    """Eq. (1): the reduced state's velocity ``(om y + e_x, -nu - om x + e_y)`` for the pursuer's forward speed ``nu``
    and turn rate ``om`` (:func:`wheel_motion`) and the evader's velocity ``(e_x, e_y)`` in the robot frame (arrays
    broadcast)."""
    return om * y + ex, -nu - om * x + ey


def world_start(x0, y0):
    """The world poses of games starting at reduced states ``(x0, y0)``: the pursuer at the origin heading along y.

    Parameters
    ----------
    x0, y0 : numpy.ndarray, shape ``(n,)``
        The reduced starts.

    Returns
    -------
    tuple of numpy.ndarray
        ``(Px, Py, theta, Ex, Ey)``, fresh arrays (at ``theta = pi/2`` the frames agree).
    """
    n = x0.size
    return np.zeros(n), np.zeros(n), np.full(n, math.pi / 2), x0.astype(float).copy(), y0.astype(float).copy()


def interpolated_capture(t, dt: float, d0, d1, l: float):
    """The capture time of steps from distance ``d0 > l`` to ``d1 <= l``: linear in the distance over the step.

    Parameters
    ----------
    t : float or numpy.ndarray
        The steps' start times.
    dt : float
        The step.
    d0, d1 : numpy.ndarray
        The pursuer-evader distance at the start and the end of the steps.
    l : float
        The capture radius.

    Returns
    -------
    numpy.ndarray
        ``t + dt clip((d0 - l) / (d0 - d1), 0, 1)`` (error ``O(dt^2)`` for a transversal capture).
    """
    return t + dt * np.clip((d0 - l) / np.where(d0 > d1, d0 - d1, 1.0), 0.0, 1.0)


def rk4_reduced_step(rhs, x, y, nu, om, t, dt: float):
    """One classical Runge-Kutta step of Eq. (1) in the reduced frame, the pursuer's ``(nu, omega)`` held.

    Parameters
    ----------
    rhs : callable
        ``rhs(x, y, nu, om, t) -> (x', y')``.
    x, y, nu, om, t : numpy.ndarray
        The states, the held motion and the times, shape ``(m,)``.
    dt : float
        The step.

    Returns
    -------
    tuple of numpy.ndarray
        The states after ``dt``.
    """
    k1 = rhs(x, y, nu, om, t)
    k2 = rhs(x + 0.5 * dt * k1[0], y + 0.5 * dt * k1[1], nu, om, t + 0.5 * dt)
    k3 = rhs(x + 0.5 * dt * k2[0], y + 0.5 * dt * k2[1], nu, om, t + 0.5 * dt)
    k4 = rhs(x + dt * k3[0], y + dt * k3[1], nu, om, t + dt)
    return (x + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]),
            y + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]))
