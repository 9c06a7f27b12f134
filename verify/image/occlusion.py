"""Missed detections (occlusion) in the closed loop of the image law (Sec. 6.3: "robust to occlusions").

The camera takes frames at ``fps``; in frame ``k`` the evader's image point is detected or not
(:func:`detection_schedule`: independently with probability ``p``, or in bursts, a two-state Markov
chain with the same stationary detection probability and a given mean length of a run of misses).
While the evader is detected the pursuer plays the image law on the detection (continuous
observation, as in ``theorem-3``'s closed loop: the exact event-driven simulator). On a missed frame
the law has nothing to decide on, and the pursuer HOLDS: it keeps the action of the last detection
(for a static law this is acting on the last detection, and the same as holding the last action up to
an event exactly at the frame boundary). Before the first detection there is no action to hold and
the pursuer stands still (``u1 = u2 = 0``).

:func:`play_with_misses` runs this in the exact simulator (:func:`verify.game.simulate.simulate_matches`,
called, not re-implemented), one run of detected or of missed frames at a time, every game restarted
from the reduced state where its previous run ended (exact for a feedback evader of constant speed,
which sees only the reduced state). With every frame detected it is one call of the simulator with
the law, i.e. the no-miss run itself.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..game.simulate import Match, simulate_matches
from ..params import GameParameters

__all__ = ["ConstantPursuer", "OffsetPursuer", "MissPlay", "detection_schedule", "play_with_misses",
           "seven_point_frame_probability"]


def seven_point_frame_probability(p) -> np.ndarray:
    """``p^7``: the probability that all seven points a 1-D trifocal tensor estimate needs are detected.

    A count (seven independent detections of probability ``p`` each, Sec. 6.3 and [17]), not a model of
    that estimator: the image law needs one point per frame, so its frame succeeds with probability ``p``.
    """
    return np.asarray(p, float) ** 7


def detection_schedule(rng: np.random.Generator, n_games: int, n_frames: int, p: float,
                       mean_burst: float | None = None) -> np.ndarray:
    """Which frames detect the evader: a boolean array ``(n_games, n_frames)``.

    Parameters
    ----------
    rng : numpy.random.Generator
        The draws.
    n_games, n_frames : int
        Games and frames per game.
    p : float
        The (stationary) detection probability of a frame, in ``[0, 1]``.
    mean_burst : float or None
        ``None``: frames detected independently. Else the mean length (frames, ``>= 1``) of a run of
        misses: a two-state Markov chain with ``P(hit | miss) = 1 / mean_burst`` and ``P(miss | hit)``
        chosen so that the stationary detection probability is ``p`` (needs ``(1 - p) <= p mean_burst``);
        the first frame is drawn from the stationary law.

    Returns
    -------
    numpy.ndarray
        ``True`` where the frame detects the evader.
    """
    if not 0.0 <= p <= 1.0:
        raise ValueError(f"p = {p}: a probability is in [0, 1]")
    u = rng.random((n_games, n_frames))
    if mean_burst is None or p in (0.0, 1.0):
        return u < p
    if mean_burst < 1:
        raise ValueError(f"mean_burst = {mean_burst}: a run of misses has at least one frame")
    recover = 1.0 / mean_burst
    fall = (1.0 - p) * recover / p
    if fall > 1.0:
        raise ValueError(f"p = {p}, mean_burst = {mean_burst}: no chain has these (need 1 - p <= p mean_burst)")
    out = np.empty((n_games, n_frames), bool)
    out[:, 0] = u[:, 0] < p
    for k in range(1, n_frames):
        prev = out[:, k - 1]
        out[:, k] = np.where(prev, u[:, k] >= fall, u[:, k] < recover)
    return out


@dataclass(frozen=True)
class ConstantPursuer:
    """A pursuer that holds the wheel speeds ``(u1, u2)`` whatever the state (the held action of a miss)."""

    u1: float
    u2: float

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` at every state."""
        shape = np.shape(x)
        return np.full(shape, self.u1), np.full(shape, self.u2)


@dataclass(frozen=True)
class OffsetPursuer:
    """``inner`` played at the times ``t + offset`` (a run restarted at local time 0 keeps its frame clock)."""

    inner: object
    offset: float

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``inner.controls`` at the shifted times."""
        tt = None if t is None else np.asarray(t, float) + self.offset
        return self.inner.controls(x, y, tt, speed)


@dataclass(frozen=True)
class MissPlay:
    """Outcome of :func:`play_with_misses` (arrays of shape ``(n,)``).

    ``ended_by`` follows :data:`verify.game.simulate.ENDINGS`; ``capture_time`` is ``nan`` unless
    captured; ``runs`` counts the simulator runs (detected and missed) of each game; ``held`` the missed
    frames the game played before it ended.
    """

    capture_time: np.ndarray
    ended_by: np.ndarray
    t_end: np.ndarray
    x_end: np.ndarray
    y_end: np.ndarray
    runs: np.ndarray
    held: np.ndarray

    @property
    def captured(self) -> np.ndarray:
        """Games that ended in capture."""
        return self.ended_by == "captured"


def _run_end(row: np.ndarray, k: int) -> int:
    """The first frame after ``k`` whose detection differs from frame ``k``'s (``len(row)`` if none)."""
    diff = np.flatnonzero(row[k:] != row[k])
    return int(k + diff[0]) if diff.size else row.size


def play_with_misses(params: GameParameters, law, evader, x0, y0, detected: np.ndarray, fps: float,
                     t_max: float = 30.0, **sim) -> MissPlay:
    """The image law with missed detections and hold, in the exact simulator.

    Parameters
    ----------
    params : GameParameters
        The game.
    law : Pursuer
        The image law as a pure pursuer (:class:`verify.image.strategy.ImageStrategy`, or
        :class:`NoisyImagePursuer`: its frame clock is kept by :class:`OffsetPursuer`).
    evader : Evader
        A feedback evader at constant speed (``Gamma_P(Ve_max)``): it sees only the reduced state, so a
        restart from the reduced state is exact.
    x0, y0 : array_like
        Starts, shape ``(n,)``.
    detected : numpy.ndarray
        ``(n, n_frames)`` booleans (:func:`detection_schedule`); frames beyond its end count as detected.
    fps : float
        Frames per second.
    t_max : float
        The time bound of every game.
    **sim
        Further keywords of :func:`verify.game.simulate.simulate_matches`.

    Returns
    -------
    MissPlay
    """
    X = np.atleast_1d(np.asarray(x0, float)).ravel().copy()
    Y = np.atleast_1d(np.asarray(y0, float)).ravel().copy()
    n = X.size
    detected = np.asarray(detected, bool).reshape(n, -1)
    n_frames = detected.shape[1]
    t = np.zeros(n)
    frame = np.zeros(n, np.int64)
    hold = np.full((n, 2), np.nan)               # the held action; nan before the first detection
    ended = np.full(n, "", dtype=object)
    T = np.full(n, np.nan)
    runs = np.zeros(n, np.int64)
    held = np.zeros(n, np.int64)
    while True:
        live = np.flatnonzero(ended == "")
        if live.size == 0:
            break
        matches, spans = [], []
        for g in live:
            k = int(frame[g])
            if k >= n_frames or detected[g, k]:
                k_end = _run_end(detected[g], k) if k < n_frames else n_frames
                last = k_end >= n_frames
                pursuer = law if t[g] == 0.0 else OffsetPursuer(law, float(t[g]))
                kind = "law"
            else:
                k_end = _run_end(detected[g], k)
                last = False
                u = hold[g] if np.isfinite(hold[g, 0]) else (0.0, 0.0)
                pursuer = ConstantPursuer(float(u[0]), float(u[1]))
                kind = "hold"
                held[g] += k_end - k
            dur = t_max - t[g] if last else min(k_end / fps, t_max) - t[g]
            matches.append(Match(pursuer, evader, X[g:g + 1], Y[g:g + 1], t_max=max(dur, 1e-300)))
            spans.append((g, kind, k_end, last or k_end / fps >= t_max))
        plays = simulate_matches(params, matches, **sim)
        for (g, kind, k_end, final), pl in zip(spans, plays):
            runs[g] += 1
            why = str(pl.ended_by[0])
            if why == "captured":
                ended[g], T[g] = "captured", t[g] + float(pl.capture_time[0])
            elif why != "t_max" or final:
                ended[g] = why
            X[g], Y[g] = float(pl.x_end[0]), float(pl.y_end[0])
            t[g] = t[g] + float(pl.t_end[0])
            frame[g] = k_end
            if kind == "law" and ended[g] == "":
                u1, u2 = law.controls(X[g:g + 1], Y[g:g + 1], np.array([t[g]]))
                if np.isfinite(u1[0]):
                    hold[g] = (float(u1[0]), float(u2[0]))
    return MissPlay(T, ended.astype(str), t, X, Y, runs, held)
