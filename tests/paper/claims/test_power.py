"""Issue 15: every sampled method measures its power, the smallest perturbation of its object its own sample detects.

The perturbed partition (``Partition.perturbed``) is the partition when nothing is displaced, bit for bit, and its
displacements mean what they say; table-1's characteristics-vs-partition sees a 1% shift of the TS (radially and along
the straight paths, the fault that once went unseen: 0 disagreements of 1,347 states) and records a power of at most
1e-2 at the paper's parameters; the inclusion checks of lemma-1 and remark-2 detect a displacement once it exceeds the
slack between the two regions.
"""
import math

import numpy as np
import pytest

import verify.paper.claims  # noqa: F401  (declares the catalogue and attaches the checks)
from verify.paper.claims import lemma1, table1, theorem4
from verify.paper.claims._power import smallest_detected
from verify.paper.game import Partition
from verify.paper.game.characteristics import retro_characteristic, up_costate
from verify.paper.game.partition import Perturbation
from verify.paper.game.phase import barrier_phase_diagram
from verify.paper.params import DEFAULTS, GameParameters
from verify.core import Context

QUICK = Context(params=DEFAULTS, quick=True)
PARAMS = [DEFAULTS, GameParameters(l=2.0, b=0.4, Vp_max=1.5, Ve_max=0.5, Ve=0.2, q1=(3.0, 1.0)),
          GameParameters(l=1.0, b=1.0, Vp_max=1.0, Ve_max=0.7, Ve=0.4, q1=(2.0, 1.0))]
FIELDS = ("region", "u1", "u2", "near_boundary", "tau_straight")


@pytest.fixture(scope="module")
def table_1_sample():
    P = Partition.from_params(DEFAULTS)
    p = DEFAULTS
    return P, table1._table_1_sample(P.surfaces, 10, p.l * p.Vp_max / p.Ve_max, (0.01, 0.1, 0.5, 0.9, 0.99, 0.999))


@pytest.mark.parametrize("p", PARAMS, ids=["paper", "narrow", "wide"])
def test_the_unperturbed_copy_is_the_partition_bit_for_bit(p):
    P = Partition.from_params(p)
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-5, 5, (2, 50_000)) * p.l
    x[:200], y[200:400] = 0.0, 0.0                       # the axes: the US, the segment Y, the DS
    S = P.surfaces
    tx, ty = S.transition_surface(np.linspace(S.s_c, S.usable_part_angle, 200))
    x, y = np.concatenate([x, tx, -tx * (1 + 1e-13)]), np.concatenate([y, ty, ty])   # on and beside the TS
    for Q in (P.perturbed(), P.perturbed(ts=0.0, bs=0.0, y_c=0.0, tau_s=0.0, up=0.0)):
        assert Q != P and Q.perturbation is not None
        for margins in (True, False):
            a, b = P.classify(x, y, margins=margins), Q.classify(x, y, margins=margins)
            for f in FIELDS:
                u, v = getattr(a, f), getattr(b, f)
                assert (u is None and v is None) or np.array_equal(u, v, equal_nan=True), f


def test_radial_displacements_follow_the_polar_description():
    """On the TS's angles Region I is l < r < (1 + ts) r_TS(phi), on the BS's l < r <= (1 + bs) r_B(phi)."""
    P = Partition.from_params(DEFAULTS)
    S = P.surfaces
    rng = np.random.default_rng(3)
    phi = rng.uniform(1e-3, S.usable_part_angle - 1e-3, 4000)
    on_ts = phi < S.phi_TS
    R = np.where(on_ts, S.ts_radius(np.where(on_ts, phi, 0.1)), S.barrier_radius(np.where(on_ts, S.phi_TS, phi)))
    for e in (0.01, -0.01, 0.1):
        for kind, wedge in (("ts", on_ts), ("bs", ~on_ts)):
            k = np.where(wedge, 1 + e, 1.0)
            r = R * k * rng.uniform(0.9, 1.1, phi.size)
            c = P.perturbed(**{kind: e}).classify(r * np.sin(phi), r * np.cos(phi))
            want = (r < R * k) & (r > S.l)
            keep = ~c.near_boundary & (np.abs(r / (R * k) - 1) > 1e-9)
            assert keep.sum() > 3900 and not np.any((c.straight != want) & keep), (kind, e)


def test_displacements_move_the_boundaries_they_name():
    P = Partition.from_params(DEFAULTS)
    S = P.surfaces
    tx, ty = (float(v) for v in S.transition_surface(0.8))
    # the TS moved along the straight path through this point: the state just past the switch becomes straight
    assert not P.classify(tx * 1.001, ty * 1.001).straight
    assert P.perturbed(tau_s=0.05).classify(tx * 1.001, ty * 1.001).straight
    assert not P.perturbed(tau_s=-0.05).classify(tx * 0.999, ty * 0.999).straight
    # the US starts at y_c (1 + y_c)
    assert P.perturbed(y_c=0.01).classify(0.0, S.y_c * 1.005).region == 1        # the segment Y: Region I
    assert P.perturbed(y_c=-0.01).classify(0.0, S.y_c * 0.995).region == 2       # the US
    # the UP ends sooner: a state just outside the circle beside the BUP rotates
    s = S.usable_part_angle - 0.01
    r = S.l * (1 + 1e-9)
    assert P.classify(r * math.sin(s), r * math.cos(s)).straight
    assert not P.perturbed(up=0.05).classify(r * math.sin(s), r * math.cos(s)).straight
    with pytest.raises(ValueError, match="speed"):
        P.perturbed(ts=0.01).classify(1.0, 1.0, speed=0.5)
    with pytest.raises(ValueError, match="ts"):
        P.perturbed(ts=-1.0)
    with pytest.raises(ValueError, match="baseline"):
        P.perturbed(ts=0.01).classify_baseline(1.0, 1.0)


def test_a_bs_rotated_outward_changes_nothing():
    """Why Perturbation.DISPLACEMENTS leaves out a negative ``up``: the paths from beyond S head into the disc."""
    for p in PARAMS:
        P = Partition.from_params(p)
        x, y = np.random.default_rng(1).uniform(0, 4 * p.l, (2, 200_000))
        assert np.array_equal(P.classify(x, y).region, P.perturbed(up=-0.3).classify(x, y).region)
    assert all(not (k == "up" and sign < 0) for k, sign in Perturbation.DISPLACEMENTS.values())


def test_smallest_detected_brackets_a_threshold():
    for t in (3e-6, 2e-4, 0.05):
        e = smallest_detected(lambda x, t=t: x >= t)
        assert t <= e <= t * 10 ** (1 / 32) * (1 + 1e-12)
    assert smallest_detected(lambda x: True) == 1e-6
    assert smallest_detected(lambda x: False) is None
    assert smallest_detected(lambda x: x >= 0.5, hi=1.0) == pytest.approx(0.5, rel=0.08)


def test_dense_output_of_a_characteristic():
    S = Partition.from_params(DEFAULTS).surfaces
    ch = retro_characteristic(S, [S.l * math.sin(0.7), S.l * math.cos(0.7)], up_costate(S, 0.7), t_max=6 * S.l / S.speed)
    X, u = ch.at(ch.t)
    assert np.allclose(X, ch.X, rtol=0, atol=1e-12)
    first = ch.events[0][1]
    _, u = ch.at([first * (1 - 1e-6), first * (1 + 1e-6)])
    assert u[:, 0].tolist() == [S.Vp, S.Vp] and u[:, 1].tolist() == [S.Vp, -S.Vp]   # straight, then rotating


def test_table_1_sees_a_1_percent_shift_of_the_ts(table_1_sample):
    P, smp = table_1_sample
    _, keep, ok, _ = table1._table_1_compare(P, smp)
    assert keep.sum() > 1500 and not np.any(keep & ~ok)                 # the real partition: no disagreement
    for kw in ({"ts": 0.01}, {"ts": -0.01}, {"tau_s": 0.01}, {"tau_s": -0.01}, {"bs": 0.01}, {"bs": -0.01},
               {"up": 0.01}, {"y_c": 0.01}, {"y_c": -0.01}):
        _, keep, ok, _ = table1._table_1_compare(P.perturbed(**kw), smp)
        assert np.sum(keep & ~ok) > 0, kw


def test_table_1_records_its_power_at_the_paper_parameters(quick_records):
    rec = quick_records["table-1"]   # the session's quick run at the paper's parameters
    methods = {m["name"]: m["status"] for m in rec["methods"]}
    assert methods["characteristics-vs-partition"] == "verified" and methods["synthesis"] == "verified"
    power = rec["evidence"]["power"]
    cvp = power["characteristics-vs-partition"]
    assert set(Perturbation.DISPLACEMENTS) <= set(cvp) and cvp["samples"] > 1500
    assert all(cvp[k] is not None and cvp[k] <= 1e-2 for k in Perturbation.DISPLACEMENTS), cvp
    syn = {k: v for k, v in power["synthesis"].items() if k.startswith("V on")}
    assert len(syn) == 8 and all(v is not None and v <= 1e-2 for v in syn.values()), syn   # I, II, the fan, III
    assert all(v["disagree"] == 0 for v in rec["evidence"]["samples_and_disagreements"].values())


def test_inclusion_power_is_the_slack_between_the_regions():
    """remark-2's pair: displaced by just more than the recorded power, R_S(Ve_max) leaves R_S(Ve) on the sample; by
    a little less, it stays inside."""
    p = DEFAULTS
    A, B = Partition.from_params(p), Partition.from_params(p, p.Ve)
    rng = np.random.default_rng(5)
    x, y = rng.uniform(1e-6, 5 * p.l, (2, 20_000))
    xp, yp = lemma1._boundary_probes(A.surfaces, 1 - 1e-9, B.surfaces, 1 + 1e-9)
    x, y = np.concatenate([x, xp]), np.concatenate([y, yp])
    c = B.classify(x, y)
    outside = ~c.straight & ~c.near_boundary
    power = lemma1._inclusion_power(A, x, y, outside)
    assert set(power) == set(lemma1._ENLARGING)
    for label in ("TS scaled radially outward", "BS scaled radially outward"):
        e = power[label]
        assert e is not None and 1e-3 < e < lemma1.INCLUSION_POWER_HI, (label, e)
        k, sign = Perturbation.DISPLACEMENTS[label]
        for f, leaves in ((1.0, True), (0.9, False)):
            a = A.perturbed(**{k: sign * e * f}).classify(x, y)
            assert bool(np.any(a.straight & ~a.near_boundary & outside)) is leaves, (label, f)


def test_usable_part_and_phase_diagram_record_their_power(quick_records):
    rec = quick_records["usable-part"]   # the session's quick run at the paper's parameters
    assert {m["name"]: m["status"] for m in rec["methods"]}["geometric-partition"] == "verified"
    pw = rec["evidence"]["power"]["geometric-partition"]
    assert pw["BS rotated inward (the usable part's bound cos S scaled up)"] <= 1e-2
    assert pw["BS scaled radially inward"] <= 1e-2
    pd = barrier_phase_diagram(81, smallest_detected)
    assert pd["disagree"] == 0 and all(v is not None and v <= 1e-2 for k, v in pd["power"].items() if k.startswith("boundary"))
    pw = quick_records["eq-9"]["evidence"]["power"]["characteristics"]
    assert all(1e-9 < v <= 2e-8 for k, v in pw.items() if k.startswith(("Eq.", "tau_s")))


def test_theorem_4_records_the_phase_diagram_power(monkeypatch):
    for name in ("_capture_by_simulation", "_capture_open_side", "_escape_viability", "_closed_side", "_capture_basin_by_hji",
                 "_strategy_mirror"):
        monkeypatch.setattr(theorem4, name, lambda out, ctx: None)   # the games: not this test's subject
    out = theorem4.theorem_4(QUICK)
    pw = out.evidence["power"]["phase-diagram"]
    assert "power" not in out.evidence["phase_diagram"]
    assert all(v is not None and v <= 1e-2 for k, v in pw.items() if k.startswith("boundary")) and pw["grid_points"] == 81 ** 2
    (pd,) = [m for m in out.methods if m.name == "phase-diagram"]
    assert "power: the boundary displaced by" in pd.detail
