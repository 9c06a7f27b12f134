"""The one closed-loop engine: the players as protocols, the exact event-driven mode and the sampled-data mode.

The players are the protocols of :mod:`verify.paper.game.protocols` (a pursuer's ``controls``, an evader's
``heading``, ``branch`` and ``direction_at``, a speed schedule); :mod:`.players` groups them into
:class:`Match` es and calls each distinct object once per round on all its games (a :class:`HoldPursuer` of the
sampled mode also receives its previous controls). Both modes move the players with the same primitives
(:mod:`.motion`: the robot frame, the reduced state, the exact arc, the interpolated capture) and bound every run.

* The event-driven mode (:mod:`.exact`, its paths and event search in :mod:`.segment`): closed-form arcs between
  events, events bisected to ulps, an adaptive Dormand-Prince step where the evader's feedback turns within a
  segment, sliding on the US. :func:`simulate`, :func:`simulate_matches`, :func:`simulate_one`,
  :func:`simulate_batch`; the outcome is a :class:`Play` (with :class:`Trajectory` s when recorded).
* The sampled-data mode (:mod:`.sampled`): both feedbacks held over each sampling interval, a hold integrated
  exactly (the arc and the evader's straight segment) or, for the image claims' fixed-step loop, by one RK4 step
  in the reduced frame (``integrator="rk4"``); memory, missed detections. :func:`play_sampled`,
  :func:`play_sampled_matches`; the outcome is a :class:`SampledPlay`.

The independent reference (:mod:`verify.paper.game.crosscheck`, ``solve_ivp``) does not use this engine.
"""
from verify.paper.game.play.exact import ENDINGS, Play, Trajectory, simulate, simulate_batch, simulate_matches, simulate_one
from verify.paper.game.play.players import (FunctionPursuer, HoldPursuer, Match, ReducedEvader, StraightLines,
                                            reduced_evader, straight_evader)
from verify.paper.game.play.sampled import INTEGRATORS, SampledPlay, play_sampled, play_sampled_matches, rotation_limited_hold

__all__ = ["ENDINGS", "Play", "Trajectory", "simulate", "simulate_batch", "simulate_matches", "simulate_one", "Match",
           "HoldPursuer", "FunctionPursuer", "ReducedEvader", "StraightLines", "reduced_evader", "straight_evader",
           "INTEGRATORS", "SampledPlay", "play_sampled", "play_sampled_matches", "rotation_limited_hold"]
