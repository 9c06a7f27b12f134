"""The rigorous best-reply bound of ``verify.paper.certify.reply``: its key inequality is machine-checked, it is a true lower
bound (never above a pursuer's actual reply), it is tight, and it cannot certify a time beyond the true capture."""
import math

import numpy as np
from flint import arb, fmpq

from verify.paper.certify.reply import _Potential, exact_direction, float_line_bound, line_capture_lower_bound
from verify.paper.certify.reply_inequality import potential_inequality_certificate, potential_rate_identity
from verify.paper.certify.reply_methods import reply_bound_witness, witness_method
from verify.paper.certify.reply_values import region3_value_enclosure, synthesis_value_enclosure, us_value
from verify.prover.arb import to_fmpq
from verify.paper.params import GameParameters

P = GameParameters()          # l = 1, b = 0.75, Vp = 1, Ve_max = 0.6, Ve = 0.3
EX = P.exact()


def _g(x, y, b):
    """The potential at the reduced frame's pursuer, independently in floats."""
    D = math.hypot(x, y)
    return D + min(b, D) * math.atan2(abs(x), abs(y))


# ----- the proof's key step ---------------------------------------------------------------------------------
def test_vertex_inequalities_are_proven_and_a_shift_refutes_the_tight_ones():
    c = potential_inequality_certificate()
    assert c["proven"] and set(c["inequalities"]) == {"A1", "A2", "A3", "B1", "B2", "B3"}
    assert all(v["verdict"] == "proven" for v in c["inequalities"].values())
    # each tight inequality holds with equality somewhere: h - 1/1000 >= 0 is false and gets a rigorous witness
    s = potential_inequality_certificate(shift="1/1000")
    assert not s["proven"]
    for name in ("A1", "A2", "A3", "B1", "B2", "B3"):
        assert s["inequalities"][name]["verdict"] == "refuted", name
        assert s["inequalities"][name]["witness"] is not None
    # an exhausted budget is undecided, never proven
    assert potential_inequality_certificate(max_boxes=0)["inequalities"]["A1"]["verdict"] == "undecided"


def test_rates_of_distance_and_angle_are_exact():
    assert potential_rate_identity()


def test_potential_decreases_no_faster_than_the_cost_along_random_motions():
    """Integrate exact unicycle arcs under random admissible wheel speeds: g never drops by more than the cost."""
    rng = np.random.default_rng(3)
    b, Vp, dt = 0.75, 1.0, 1e-4
    worst = math.inf
    for _ in range(4000):
        X = rng.uniform(-3, 3, 2)
        P0 = X + rng.uniform(0.05, 2.5) * np.array([math.sin(a := rng.uniform(0, 2 * math.pi)), math.cos(a)])
        th = rng.uniform(-math.pi, math.pi)
        u1, u2 = rng.choice([-Vp, Vp, rng.uniform(-Vp, Vp)], 2)
        nu, om = (u1 + u2) / 2, (u2 - u1) / (2 * b)

        def g(Pp, t):
            r = X - Pp
            h = np.array([math.cos(t), math.sin(t)])
            D = math.hypot(*r)
            ang = math.acos(max(-1.0, min(1.0, float(h @ r) / D)))
            return D + min(b, D) * min(ang, math.pi - ang)
        th1 = th + om * dt
        if abs(om) > 1e-12:
            P1 = P0 + nu / om * np.array([math.sin(th1) - math.sin(th), math.cos(th) - math.cos(th1)])
        else:
            P1 = P0 + nu * dt * np.array([math.cos(th), math.sin(th)])
        cost = (abs(nu) + b * abs(om)) * dt
        worst = min(worst, (g(P1, th1) - g(P0, th)) + cost)
    assert worst > -1e-7   # second order in dt; a wrong coefficient would show as -O(dt)


# ----- the certificate ---------------------------------------------------------------------------------------
def test_value_is_an_enclosure_at_points_and_a_lower_bound_on_boxes():
    rng = np.random.default_rng(5)
    pot = _Potential(EX["l"], EX["b"], EX["Vp_max"], EX["Ve_max"], (fmpq(1, 3), fmpq(5, 2)), exact_direction(0.7))
    ux, uy = (float(v) for v in exact_direction(0.7))
    for _ in range(200):
        t0, w0 = rng.uniform(0, 4), rng.uniform(0, 6.3)
        dt, dw = rng.uniform(0, 0.3, 2)
        T = arb.union(arb(fmpq(round(t0 * 1e6), 10**6)), arb(fmpq(round((t0 + dt) * 1e6), 10**6)))
        W = arb.union(arb(fmpq(round(w0 * 1e6), 10**6)), arb(fmpq(round((w0 + dw) * 1e6), 10**6)))
        lo = pot.value(T, W).lower()
        for _ in range(20):
            t, w = rng.uniform(float(T.lower()), float(T.upper())), rng.uniform(float(W.lower()), float(W.upper()))
            x, y = 1 / 3 + 0.6 * ux * t + math.sin(w), 2.5 + 0.6 * uy * t + math.cos(w)
            assert float(lo) <= _g(x, y, 0.75) - t + 1e-12
        # the gradient enclosure contains a finite difference at a smooth interior point
        tc, wc = float(T.mid()), float(W.mid())
        G = pot.gradient(T, W)
        if not G[0].is_finite():
            continue
        f = lambda t, w: _g(1 / 3 + 0.6 * ux * t + math.sin(w), 2.5 + 0.6 * uy * t + math.cos(w), 0.75) - t  # noqa: E731
        h = 1e-7
        if dt > 2 * h and dw > 2 * h:
            assert G[0].lower() - 1e-5 <= (f(tc + h, wc) - f(tc - h, wc)) / (2 * h) <= G[0].upper() + 1e-5
            assert G[1].lower() - 1e-5 <= (f(tc, wc + h) - f(tc, wc - h)) / (2 * h) <= G[1].upper() + 1e-5
    # at an exact point the value is a true enclosure
    v = pot.value(arb(1), arb(2))
    x, y = 1 / 3 + 0.6 * ux + math.sin(2), 2.5 + 0.6 * uy + math.cos(2)
    assert v.lower() <= _g(x, y, 0.75) - 1 <= v.upper()


def test_exact_direction_is_a_unit_vector_near_the_heading():
    for a in (0.0, 0.3, -1.2, 2.9, -3.1, math.pi):
        ux, uy = exact_direction(a)
        assert ux * ux + uy * uy == 1
        assert abs(float(ux) - math.sin(a)) < 1e-6 and abs(float(uy) - math.cos(a)) < 1e-6


def test_radial_flight_on_the_US_gives_exactly_V_and_no_more():
    """On the US against radial flight the bound is V = (y - l)/(Vp - Ve) (G = 0 at t = V): asking a little more is
    never proven; a little less is."""
    V = us_value(EX, EX["Ve_max"], "5/2")
    assert V == fmpq(15, 4)
    kw = dict(params_exact=EX, E0=(0, "5/2"), direction=(0, 1), speed=EX["Ve_max"])
    below = line_capture_lower_bound(t_max=V - fmpq(1, 1000), **kw)
    assert below.verdict == "proven" and below.min_G > 0
    at = line_capture_lower_bound(t_max=V, max_boxes=3000, **kw)
    assert at.verdict != "proven"
    above = line_capture_lower_bound(t_max=V + fmpq(1, 1000), **kw)
    assert above.verdict == "not reached" and above.witness is not None
    assert abs(float_line_bound(1, 0.75, 1, 0.6, (0, 2.5), (0, 1)) - 3.75) < 1e-9


def test_oblique_line_on_the_US_refutes_V_rigorously():
    """The lead's sanity case: (0, 2.5), 17.1 deg off the heading: the bound is ~3.846 (CasADi 3.846) > V = 3.75."""
    alpha = math.radians(-17.111532598378197)
    u = exact_direction(alpha)
    fb = float_line_bound(1, 0.75, 1, 0.6, (0, 2.5), (float(u[0]), float(u[1])))
    assert abs(fb - 3.8462293) < 1e-6
    w = reply_bound_witness(P, (0.0, 2.5), alpha, 0.6, arb(fmpq(15, 4)), "exact", ocp_bound=3.8462293077678766)
    assert w["rigorous"] and w["record"]["kind"] == "witness" and w["record"]["verdict"] == "proven"
    assert w["record"]["boxes"] > 0 and fmpq(*map(int, w["t_max"].split("/"))) > fmpq(15, 4)
    # a claimed value above the bound is not refuted: the witness does not decide
    w2 = reply_bound_witness(P, (0.0, 2.5), alpha, 0.6, arb(fb + 1e-3), "deliberately above the bound")
    assert not w2["rigorous"] and w2["record"]["verdict"] == "undecided"
    # an exhausted budget is undecided, never proven
    w3 = reply_bound_witness(P, (0.0, 2.5), alpha, 0.6, arb(fmpq(15, 4)), "exact", max_boxes=3)
    assert not w3["rigorous"] and w3["bound"]["verdict"] == "undecided"


def test_witness_method_statuses():
    alpha = math.radians(-17.111532598378197)
    good = {"state": (0.0, 2.5), "alpha": alpha, "speed": 0.6, "claimed": arb(fmpq(15, 4)), "claimed_label": "exact"}
    bad = {**good, "claimed": arb(3.9)}
    none = {**good, "claimed": None, "reason": "no closed form"}
    assert witness_method(P, [])["status"] == "skipped"
    assert witness_method(P, [bad, none])["status"] == "failed"
    w = witness_method(P, [bad, good])
    assert w["status"] == "refuted" and "not the check's own witness" in w["detail"]
    assert [r["verdict"] for r in w["records"]] == ["undecided", "proven"]


def test_bound_never_exceeds_casadi_replies_and_is_tight():
    """A pursuer's actual reply (CasADi rotate-then-straight, and the unstructured OCP) is an upper bound on the best
    reply: the certificate must never prove capture after it; it does prove it slightly before (the bound is tight)."""
    from verify.paper.ocp import general_min_time, structured_min_time
    rng = np.random.default_rng(11)
    done = tight = 0
    while done < 5:
        x, y = rng.uniform(-4, 4, 2)
        if math.hypot(x, y) < 1.3:
            continue
        u = exact_direction(rng.uniform(-math.pi, math.pi))
        af = math.atan2(float(u[0]), float(u[1]))
        st = structured_min_time(P, x, y, af, 0.6)
        T = st.T
        if done < 2:
            g = general_min_time(P, x, y, af, 0.6, N=60)
            if g.converged:
                T = min(T, g.T)
        fb = float_line_bound(1, 0.75, 1, 0.6, (x, y), (float(u[0]), float(u[1])))
        assert fb <= T + 1e-6
        kw = dict(params_exact=EX, E0=(float(x), float(y)), direction=u, speed=EX["Ve_max"])
        assert line_capture_lower_bound(t_max=T + 1e-6, max_boxes=5000, **kw).verdict != "proven"
        if st.phases[1] * P.Vp_max >= P.b:
            # the reply drives at least b after its turn: the bound is that reply (potential exact for D >= b)
            assert abs(fb - T) < 1e-6
            assert line_capture_lower_bound(t_max=T - 1e-3, **kw).verdict == "proven"
            tight += 1
        done += 1
    assert tight >= 2


def test_region3_value_is_enclosed_and_a_too_small_box_does_not_decide():
    from verify.paper.game import Synthesis
    Sy = Synthesis.from_params(P, P.Ve)
    x, y = 3.4672985779417793, 2.8199044178329835       # proposition-1's witness at Ve = 0.3
    enc = synthesis_value_enclosure(Sy, EX, x, y)
    assert enc["family"] == "III" and enc["value"] is not None
    assert enc["value"].contains(arb(enc["float_V"])) or abs(float(enc["value"].mid()) - enc["float_V"]) < 1e-8
    assert enc["value"].rad() < 1e-9 and abs(float(enc["value"].mid()) - 5.91133237) < 1e-7
    q, sg = (float(arb(s.split(" +/-")[0].strip("["))) for s in (enc["krawczyk"]["q"], enc["krawczyk"]["sigma"]))
    tiny = region3_value_enclosure(EX, EX["Ve"], x, y, (q, sg), radius="1e-30")
    assert not tiny["proven"] and tiny["value"] is None
    # on the US the value is exact
    us = synthesis_value_enclosure(Synthesis.from_params(P), EX, 0.0, 2.5)
    assert us["family"] == "US" and us["value"] == arb(fmpq(15, 4))


def test_a_broken_solver_claiming_a_later_capture_is_not_certified(monkeypatch):
    """universal-surface with a solver that reports radial flight as forcing V + 0.05: the float method refutes, the
    rigorous witness does not (against radial flight the true bound is V), so the refutation is not called rigorous."""
    import verify.paper.claims.singular_surfaces as oc
    from verify.core import REGISTRY, Context, Status

    def inflated(params, states, speed, jobs=2, **kw):
        return [{"x": x, "y": y, "value": (abs(y) - P.l) / (P.Vp_max - P.Ve_max) + 0.05, "alpha": 0.0 if y > 0 else math.pi,
                 "action": "straight", "general_converged": False} for x, y in states]
    monkeypatch.setattr(oc, "solve_batch", inflated)
    out = REGISTRY["universal-surface"].check(Context(params=P, quick=True, jobs=1))
    m = {r.name: r for r in out.methods}
    assert m["evader-optimality-ocp"].status is Status.REFUTED
    assert m["reply-bound-witness"].status is Status.FAILED and m["reply-bound-witness"].detail.startswith("undecided")
    certs = [c for c in out.evidence["certificates"] if c["method"] == "reply-bound-witness"]
    assert certs and all(c["verdict"] == "undecided" and c["kind"] == "witness" for c in certs)


# ----- certified lower bounds of the corrected statements ------------------------------------------------------------
US_ALPHA = math.radians(-17.111532598378197)   # universal-surface's OCP line at (0, 2.5)
US_L = 3.8462293077678766                       # its OCP bound
#: a Region III state of partition-ocp's solves (paper parameters): OCP line, bound and the synthesis' float V
R3 = {"x": 0.6574298691268377, "y": -3.9816230513508453, "alpha": 2.7918877632211316, "lower_bound": 7.9800655871625965,
      "synthesis_value": 7.898819350483885}


def test_value_lower_bound_certifies_the_stated_bound_where_tight():
    from verify.paper.certify.reply_methods import SLACK, value_lower_bound
    r = value_lower_bound(P, (0.0, 2.5), US_ALPHA, 0.6, fmpq(15, 4), line_bound=US_L, threshold_label="V")
    assert r["proven"] and r["strong"] and r["tight"]
    T_lb = r["T_lb"]
    assert fmpq(15, 4) < T_lb <= to_fmpq(US_L) - SLACK * (1 + to_fmpq(US_L)) and r["t_proven"] == str(T_lb)
    rec = r["record"]
    assert rec["kind"] == "point" and rec["verdict"] == "proven" and rec["boxes"] > 0 and rec["domain"]["t"][1] == str(T_lb)
    # T_lb is the largest time of the slack: asking the bound itself plus a little is never proven
    above = line_capture_lower_bound(EX, (0, fmpq(5, 2)), exact_direction(US_ALPHA), EX["Ve_max"],
                                     to_fmpq(r["potential_bound"] + 1e-6), max_boxes=3000)
    assert above.verdict != "proven"


def test_a_false_later_capture_is_not_certified_and_an_exhausted_budget_is_undecided():
    """Radial flight forces exactly V = 15/4 (G = 0 at t = V): an OCP claiming 3.8 is neither tight nor certified."""
    from verify.paper.certify.reply_methods import lower_bound_method, value_lower_bound
    r = value_lower_bound(P, (0.0, 2.5), 0.0, 0.6, fmpq(15, 4), line_bound=3.8)
    assert not r["proven"] and not r["strong"] and not r["tight"] and r["record"]["verdict"] == "undecided"
    cand = {"state": (0.0, 2.5), "speed": 0.6, "threshold": fmpq(15, 4), "threshold_label": "V"}
    w = lower_bound_method(P, [{**cand, "alpha": 0.0, "line_bound": 3.8, "label": "radial"},
                               {**cand, "alpha": US_ALPHA, "line_bound": US_L, "label": "oblique"}], what="V")
    assert w["status"] == "failed" and w["detail"].startswith("undecided") and "radial" in w["detail"]
    assert [rec["verdict"] for rec in w["records"]] == ["undecided", "proven"]
    tiny = lower_bound_method(P, [{**cand, "alpha": US_ALPHA, "line_bound": US_L}], what="V", max_boxes=3)
    assert tiny["status"] == "failed" and tiny["records"][0]["verdict"] == "undecided"
    none = lower_bound_method(P, [{**cand, "alpha": US_ALPHA, "threshold": None, "reason": "no enclosure"}], what="V")
    assert none["status"] == "failed" and "no enclosure" in none["detail"]
    skipped = lower_bound_method(P, [], what="V", skip_reason="nothing here")
    assert skipped["status"] == "skipped" and skipped["detail"] == "nothing here"


def test_a_tight_bound_whose_T_lb_is_unprovable_fails_the_method(monkeypatch):
    """If the float potential bound claimed 1e-3 more (a broken float side), T_lb would lie above the true bound: the
    certificate then proves only the threshold, and a tight state without T_lb proven is undecided."""
    import verify.paper.certify.reply_methods as R
    real = R.float_line_bound
    monkeypatch.setattr(R, "float_line_bound", lambda *a, **k: real(*a, **k) + 1e-3)
    cand = {"state": (0.0, 2.5), "alpha": US_ALPHA, "speed": 0.6, "threshold": fmpq(15, 4), "line_bound": US_L + 1e-3}
    r = R.value_lower_bound(P, cand["state"], US_ALPHA, 0.6, fmpq(15, 4), line_bound=cand["line_bound"])
    assert r["proven"] and r["tight"] and not r["strong"] and r["t_proven"] == str(fmpq(15, 4))
    w = R.lower_bound_method(P, [cand], what="V")
    assert w["status"] == "failed" and "T_lb not proven although the bound is tight" in w["detail"]
    # not tight (the OCP claims more than the potential bound reaches): T_lb from the potential bound, still certified
    monkeypatch.setattr(R, "float_line_bound", real)
    w2 = R.lower_bound_method(P, [{**cand, "line_bound": US_L + 1e-3}], what="V")
    assert w2["status"] == "certified" and "not tight" in w2["detail"] and w2["counts"]["not_tight"] == 1


def test_value_enclosure_from_float_agrees_with_the_synthesis_inversion():
    """Independent starts (a scan on the line of value V_float vs the synthesis' own inversion): the same enclosure;
    a float V off the synthesis' is not enclosed."""
    from verify.paper.certify.reply_values import value_enclosure_from_float
    from verify.paper.game import Synthesis
    Sy = Synthesis.from_params(P, P.Ve)
    x, y = 3.4672985779417793, 2.8199044178329835       # proposition-1's witness at Ve = 0.3
    ref = synthesis_value_enclosure(Sy, EX, x, y)
    enc = value_enclosure_from_float(EX, EX["Ve"], x, y, ref["float_V"])
    assert enc["value"] is not None and ref["value"] is not None
    assert enc["value"].overlaps(ref["value"]) and enc["value"].rad() < 1e-9
    off = value_enclosure_from_float(EX, EX["Ve"], x, y, ref["float_V"] + 0.01)
    assert off["value"] is None and off["reason"]
    assert value_enclosure_from_float(EX, EX["Ve_max"], 0.0, 2.5, 3.75, family="US")["value"] == arb(fmpq(15, 4))
    assert value_enclosure_from_float(EX, EX["Ve_max"], 0.5, 2.5, 3.75, family="US")["value"] is None


def test_later_capture_certificate_of_partition_ocp_corrected():
    """The claim's helper on one Region III row: certified; a row whose V is off the synthesis' (not enclosable) is
    undecided, named, and fails the method. The proof does not rest on the OCP's float bound: a row reporting a
    bound below V is still proven from the potential bound of its line."""
    import verify.paper.claims.optimal_control as oc
    from verify.core import Context, Outcome, Status
    row = {"params": 0, "stratum": "III", **R3}
    ctx = Context(params=P, quick=True, jobs=1)
    out = Outcome()
    oc._later_capture_certificate(out, [row, {**row, "stratum": "I"}], [P.to_dict()], ctx)
    m = {r.name: r for r in out.methods}["later-capture-certificate"]
    assert m.status is Status.CERTIFIED and m.detail.startswith("1 of 1 states")
    rec = out.evidence["certificates"]
    assert len(rec) == 1 and rec[0]["kind"] == "point" and rec[0]["verdict"] == "proven" and rec[0]["strong"]
    assert fmpq(*map(int, rec[0]["threshold"].split("/"))) > fmpq(7898819350483885, 10**15)
    bad = Outcome()
    rows = [row, {**row, "synthesis_value": R3["synthesis_value"] + 0.01},
            {**row, "x": 3.7718635156662392, "y": -0.24282640452111348, "alpha": 1.5297144203828625,
             "lower_bound": 9.0, "synthesis_value": 9.8024935034335}]
    oc._later_capture_certificate(bad, rows, [P.to_dict()], ctx)
    mb = {r.name: r for r in bad.methods}["later-capture-certificate"]
    assert mb.status is Status.FAILED and "undecided at 1" in mb.detail and "not at 1" in mb.detail
    assert [r["verdict"] for r in bad.evidence["certificates"]] == ["proven", "undecided", "proven"]


def test_line_beats_radial_certificate_of_universal_surface_corrected():
    import verify.paper.claims.singular_surfaces as oc
    from verify.core import Context, Outcome, Status
    ctx = Context(params=P, quick=True, jobs=1)
    rows = [{"y": 2.5, "y_over_y_c": 1.5, "lower_bound": US_L, "bound": "above"},
            {"y": 5.0, "y_over_y_c": 3.0, "lower_bound": 8.4, "bound": "below"}]
    out = Outcome()
    oc._line_beats_radial_certificate(out, P, rows, [{"alpha": US_ALPHA}, {"alpha": 0.0}], ctx)
    m = {r.name: r for r in out.methods}["line-beats-radial-certificate"]
    assert m.status is Status.CERTIFIED and m.detail.startswith("1 of 1 states")
    assert out.evidence["line_beats_radial_certificate"]["counts"]["T_lb_proven"] == 1
    none = Outcome()
    oc._line_beats_radial_certificate(none, P, rows[1:], [{"alpha": 0.0}], ctx)
    mn = {r.name: r for r in none.methods}["line-beats-radial-certificate"]
    assert mn.status is Status.SKIPPED and "nothing to certify" in mn.detail
