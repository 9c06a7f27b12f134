"""Issue 27, item 4: the mirror symmetries of Eq. (1) as checks of the HJI field, the synthesis and the partition."""
from __future__ import annotations

import math

import numpy as np
import pytest

import verify.paper.claims  # noqa: F401  (declares the catalogue)
from verify.core import Outcome, deviates, method_deviations
from verify.core.runner import run_one
from verify.paper.claims import table1, value
from verify.paper.game import Partition, Synthesis, hji
from verify.paper.game.symmetry import RELATIONS, mirror_violations, worst
from verify.paper.game.synthesis import ValueField
from verify.paper.params import DEFAULTS as P

from tests.core.test_strength import _pinned


def _axis_fault(x):
    """An x-odd error near the y-axis: 0.05 sign(x) exp(-x^2 / 0.01)."""
    return 0.05 * np.sign(x) * np.exp(-np.asarray(x) ** 2 / 0.01)


def test_the_relations_follow_from_eq1():
    """Each mirror maps Eq. (1)'s velocity field onto itself with the stated control maps (derived, not assumed)."""
    import sympy as sp
    from derivations.model import reduced_kinematics
    from derivations.symbols import u1, u2, v2, x, y
    k = reduced_kinematics()
    s, c = sp.symbols("s c")
    f = [e.subs({sp.sin(v2): s, sp.cos(v2): c}) for e in (k.xdot, k.ydot)]
    maps = {"x -> -x": {x: -x, u1: u2, u2: u1, s: -s}, "y -> -y": {y: -y, u1: -u1, u2: -u2, c: -c}}
    for name, m in maps.items():
        (sx, sy), rel = RELATIONS[name]
        image = [e.subs(m, simultaneous=True) for e in f]
        assert sp.simplify(image[0] - sx * f[0]) == 0 and sp.simplify(image[1] - sy * f[1]) == 0, name
        assert rel["u1"] == (("u2", 1.0) if name == "x -> -x" else ("u1", -1.0))


def test_the_helper_catches_a_broken_relation():
    x, y = np.linspace(0.01, 2, 20), np.linspace(0.2, 3, 20)
    good = mirror_violations(lambda x, y: {"V": x * x + y * y, "Vx": 2 * x, "Vy": 2 * y}, x, y)
    assert worst(good)[0] == 0.0
    bad = mirror_violations(lambda x, y: {"V": x * x + y * y, "Vx": 2 * x, "Vy": 2 * y + _axis_fault(x)}, x, y)
    v, where = worst(bad)
    assert v > 0.05 and where == "x -> -x: Vy(mirror) = Vy"
    assert bad["y -> -y"]["Vx(mirror) = Vx"]["max"] == 0.0


@pytest.fixture(scope="module")
def fields():
    specs = hji.grid_sequence(P, P.Ve_max, "quick")
    solved = hji.solve_fields(specs + [specs[0].full_plane()], progress=False)
    q, full = solved[0], solved[-1]
    t_edge = min(q.far_edge_first_reach(), full.far_edge_first_reach())
    xs, ys = np.meshgrid(q.x, q.y, indexing="ij")
    a, c = q.value(xs, ys), full.value(xs, ys)
    both = np.isfinite(a) & np.isfinite(c) & (np.maximum(a, c) < t_edge)
    return solved[2], q, full, t_edge, 1e-4 * float(np.nanmax(a[both]))


def _hji_method(fields):
    out = Outcome()
    ev = value.mirror_method(out, P, *fields, seed=0)
    (m,) = out.methods
    return m, ev


def test_the_hji_field_is_mirror_symmetric(fields):
    m, ev = _hji_method(fields)
    assert m.status == "verified", m.detail
    assert m.samples >= 400   # value-hji pins 415 at --quick (its run seed)
    assert max(r["max"] for rels in ev["quarter"]["relations"].values() for r in rels.values()) == 0.0
    assert ev["whole_plane"]["nodes"] > 100 and ev["across_the_axes"]["nodes"] > 100


def test_an_x_odd_gradient_fault_near_the_axis_is_caught(fields, monkeypatch, tmp_path):
    real = hji.CaptureTimeField.gradient

    def broken(self, x, y):
        gx, gy = real(self, x, y)
        return gx, gy + _axis_fault(np.broadcast_to(np.asarray(x, float), np.shape(gy)))
    monkeypatch.setattr(hji.CaptureTimeField, "gradient", broken)
    m, ev = _hji_method(fields)
    assert m.status == "refuted"
    assert any("x -> -x: Vy(mirror) = Vy" in v for v in ev["violated"])
    rec = _pinned("value-hji", run_one("value-hji", P, True, str(tmp_path)))   # the claim (its fields cached)
    assert deviates(rec) and "mirror-relations" in [d[0] for d in method_deviations(rec)]


def test_a_one_sided_difference_at_the_axes_is_caught(fields, monkeypatch):
    """The quarter field's gradient without its mirrored ghost nodes (np.gradient's one-sided differences at the
    axes): every fold relation still holds exactly, but the gradient across the axes leaves the whole plane's."""
    def one_sided(self):
        with np.errstate(invalid="ignore"):
            gx, gy = np.gradient(self.T, self.spec.h, self.spec.h)
        return np.where(np.isfinite(gx), gx, np.nan), np.where(np.isfinite(gy), gy, np.nan)
    monkeypatch.setattr(hji.CaptureTimeField, "_gradient", property(one_sided))
    fresh = tuple(hji.CaptureTimeField(f.spec, f.x, f.y, f.T, f.seconds) for f in fields[:3]) + fields[3:]
    m, ev = _hji_method(fresh)
    assert m.status == "refuted"
    assert any(v.startswith("across the axes: V") for v in ev["violated"]), ev["violated"]


def test_the_synthesis_and_the_partition_are_mirror_symmetric():
    out = Outcome()
    table1.mirror_outcome(out, Synthesis.from_params(P), 0)
    (m,) = out.methods
    assert m.status == "verified" and m.samples == 600, m.detail


def test_a_synthesis_gradient_fault_is_caught():
    Sy = Synthesis.from_params(P)

    class Broken:
        partition = Sy.partition

        def value(self, x, y):
            F = Sy.value(x, y)
            return ValueField(F.V, F.Vx, F.Vy + _axis_fault(np.broadcast_to(x, F.Vy.shape)), F.family)
    out = Outcome()
    res = table1.mirror_outcome(out, Broken(), 0)
    assert out.methods[0].status == "refuted"
    assert res["x -> -x"]["Vy(mirror) = Vy"]["max"] > 0.01
    assert res["x -> -x"]["V(mirror) = V"]["max"] == 0.0


def _unswapped(real):
    def classify(self, x, y, *a, **kw):
        c = real(self, x, y, *a, **kw)
        left = np.broadcast_to(np.asarray(x, float), c.u1.shape) < 0
        return type(c)(c.region, np.where(left, c.u2, c.u1), np.where(left, c.u1, c.u2), c.near_boundary,
                       c.tau_straight)
    return classify


def test_a_partition_that_does_not_swap_the_wheels_is_caught(monkeypatch, tmp_path):
    monkeypatch.setattr(Partition, "classify", _unswapped(Partition.classify))
    out = Outcome()
    res = table1.mirror_outcome(out, Synthesis.from_params(P), 0)
    assert out.methods[0].status == "refuted"
    assert res["x -> -x"]["u1(mirror) = u2"]["max"] == pytest.approx(2 * P.Vp_max)
    rec = _pinned("table-1", run_one("table-1", P, True, str(tmp_path)))
    assert deviates(rec) and "mirror-relations" in [d[0] for d in method_deviations(rec)]
    assert math.isfinite(res["y -> -y"]["u1(mirror) = -u1"]["max"])


def test_the_pursuers_theorem_4_plays_fold_exactly_and_a_one_sided_law_is_caught(quick_records, monkeypatch):
    """``theorem-4``/``strategy-mirror``: the session's run found the pursuers' wheels folding exactly; a pursuit law
    whose turn keeps its forward sense behind the pursuer (y < 0 only) breaks y -> -y and the method refutes."""
    from verify.core import Context
    from verify.paper.claims import theorem4
    from verify.paper.game.strategies import PursuitStrategy
    rec = {m["name"]: m for m in quick_records["theorem-4"]["methods"]}["strategy-mirror"]
    assert rec["status"] == "verified" and "largest violation 0 " in rec["detail"], rec
    real = PursuitStrategy.controls

    def behind_turns_forward(self, x, y, t=None, speed=None):
        u1, u2 = real(self, x, y)
        back = np.asarray(y) < 0
        return np.where(back, -u2, u1), np.where(back, -u1, u2)   # the back half-plane's turn reversed

    monkeypatch.setattr(PursuitStrategy, "controls", behind_turns_forward)
    out = Outcome()
    theorem4._strategy_mirror(out, Context(params=P, quick=True, figure_dir=None))
    (m,) = out.methods
    assert m.status == "refuted" and "pursuit law, y -> -y" in m.detail, m.detail
