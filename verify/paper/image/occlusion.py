"""Missed detections (occlusion) of the evader's image point (Sec. 6.3: "robust to occlusions").

The camera takes frames at ``fps``; in frame ``k`` the evader's image point is detected or not
(:func:`detection_schedule`: independently with probability ``p``, or in bursts, a two-state Markov
chain with the same stationary detection probability and a given mean length of a run of misses).
The closed loop with misses is :func:`verify.paper.image.strategy.fixed_step_play_many` with ``detected``:
on a missed frame the pursuer HOLDS the previous step's action (for a static law the same as acting
on the last detection); before the first detection it stands still. :func:`seven_point_frame_probability`
is the count behind the paper's comparison with the seven points of the 1-D trifocal tensor of [17].

(An exact event-driven version, restarting the simulator at every run of missed frames, was tried and
dropped: one simulator call per run is far too slow, and a restart on the US loses the simulator's
on-axis sliding mode, so it would measure an artefact.)
"""
from __future__ import annotations

import numpy as np

__all__ = ["detection_schedule", "seven_point_frame_probability"]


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
