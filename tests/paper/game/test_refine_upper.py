"""The sampled upper side's replay (:func:`verify.paper.game.bounds.refine_upper`): the hold halves until a row is
resolved, each replay is recorded, resolved rows are left alone, and the horizon is passed through."""
from __future__ import annotations

import verify.paper.game.bounds as bounds
from verify.paper.params import GameParameters


def test_the_hold_halves_until_resolved_and_each_replay_is_recorded(monkeypatch):
    calls = []

    def fake(p, speed, fields, states, orders, depth, general, hold=None, t_max=None):
        calls.append((len(states), hold, t_max))
        # a sampled pursuer that captures only at holds of 0.005 and below, in 10 + the state's x
        return [{"upper": 10.0 + s[1] if hold <= 0.005 else None} for s in states], {"dt": hold}
    monkeypatch.setattr(bounds, "value_bracket", fake)
    rows = [{"kind": "axis", "x": 0.0, "y": 2.0, "upper": None}, {"kind": "axis", "x": 1.0, "y": 2.0, "upper": 7.0}]
    history = bounds.refine_upper(GameParameters(), 0.6, None, {}, "quick", rows, 0.02,
                                  lambda row, u, hold: u is not None, halvings=3, t_max=30.0)
    assert calls == [(1, 0.01, 30.0), (1, 0.005, 30.0)]            # the resolved row is never replayed
    assert history == {id(rows[0]): [(0.01, None), (0.005, 10.0)]}
    assert rows[0]["upper"] == 10.0 and rows[0]["upper_hold"] == 0.005 and rows[1]["upper"] == 7.0
    # a row that never resolves keeps its last (unresolved) replay, after exactly `halvings` replays
    calls.clear()
    stuck = [{"kind": "axis", "x": 0.0, "y": 2.0, "upper": None}]
    h = bounds.refine_upper(GameParameters(), 0.6, None, {}, "quick", stuck, 0.04, lambda row, u, hold: False,
                            halvings=2)
    assert [c[1] for c in calls] == [0.02, 0.01] and len(h[id(stuck[0])]) == 2
