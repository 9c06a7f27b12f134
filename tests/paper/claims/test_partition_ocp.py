"""partition-ocp and its corrected statement: a lower bound counts one way, ties are not disagreements, gaps keep their
sign; universal-surface-corrected fails when no line beats radial flight."""
import math

import pytest

import verify.paper.claims  # noqa: F401  (registers the checks)
from verify.paper.claims import optimal_control as oc
from verify.paper.claims import singular_surfaces
from verify.paper.params import DEFAULTS
from verify.core import REGISTRY, Context, Status

TOL = oc.BOUND_RTOL


def _row(stratum="I", L=2.0, V=2.0, params=0, part="straight", ocp="straight", tie=False, general=None, x=1.0, y=1.5):
    """One solved state as :func:`optimal_control._compute_solves` stores it (line bound ``L``, synthesis ``V``)."""
    return {"params": params, "stratum": stratum, "x": x, "y": y, "alpha": 0.1, "partition_action": part,
            "ocp_action": ocp, "ocp_value": L, "synthesis_value": V, "general_action": ocp,
            "general_T": L if general is None else general, "general_switches": 1, "general_converged": True,
            "general_status": "Solve_Succeeded", "general_u0": [1.0, 1.0], "phases": [0.0, L],
            "turn_times": [L, L, math.inf], "turn_tie": tie}


def _agreeing_rows():
    rows = []
    for k, s in enumerate(oc.AGREEMENT_STRATA):
        rows += [_row(s, 2.0 + k, 2.0 + k, x=1.0 + k)]
    rows += [_row("II", 3.0 - 0.1, 3.0, part="rotate_cw", ocp="rotate_ccw", tie=True)]   # a tie near the DS, below V
    rows += [_row("III", 5.05, 5.0, part="rotate_cw", ocp="rotate_cw"), _row("beside US", 4.1, 4.0, part="rotate_ccw",
                                                                              ocp="rotate_ccw")]
    rows += [_row("beside DS", 3.7, 4.0, part="rotate_cw", ocp="rotate_ccw", tie=True)]
    return rows


_CONFIRM = [{"params": 0, "stratum": "I", "x": 1.0, "y": 1.5, "scan_value": 2.0, "ipopt_value": 2.0, "scan_minus_ipopt": 0.0}]


def _fake_solves(rows):
    return lambda ctx: {"parameter_sets": [DEFAULTS.to_dict()], "rows": rows, "confirm": _CONFIRM, "from_cache": False}


@pytest.fixture
def no_figure(monkeypatch):
    monkeypatch.setattr(oc, "_trajectories_figure", lambda ctx: {"file": "x.pdf", "caption": "a figure of trajectories"})


def _methods(out):
    return {m.name: m for m in out.methods}


def test_classify_bound_counts_one_way():
    V = 3.0
    tol = TOL * (1 + V)
    assert oc.classify_bound(V - 1.0, V) == "below"              # a lower bound below V never counts against it
    assert oc.classify_bound(V - 0.5 * tol, V) == "within"       # a tie to the tolerance is agreement, not a gap
    assert oc.classify_bound(V + 0.5 * tol, V) == "within"
    assert oc.classify_bound(V + 2 * tol, V) == "above"          # beyond the tolerance above: refutes
    assert oc.classify_bound(math.inf, V) == "undecided" and oc.classify_bound(V, math.nan) == "undecided"


def test_the_better_of_the_two_replies_is_the_bound():
    assert oc.lower_bound(_row(L=2.0, general=1.9)) == 1.9
    assert oc.lower_bound(_row(L=2.0, general=2.1)) == 2.0
    assert oc.lower_bound({**_row(L=2.0, general=1.0), "general_converged": False}) == 2.0


def test_signed_gaps_keep_their_sign():
    rows = oc.classify_rows([_row("III", 5.1, 5.0), _row("III", 5.3, 5.0), _row("beside DS", 3.0, 4.0),
                             _row("beside DS", 3.5, 4.0)])
    t = oc.stratum_table(rows)
    assert t["III"]["min_gap"] == pytest.approx(0.1) and t["III"]["max_gap"] == pytest.approx(0.3)
    assert t["III"]["above"] == 2
    assert t["beside DS"]["min_gap"] == pytest.approx(-1.0) and t["beside DS"]["max_gap"] == pytest.approx(-0.5)
    assert t["beside DS"]["below"] == 2 and t["beside DS"]["above"] == 0


def test_first_action_ties_and_anticipating_turns_are_neutral():
    assert oc.classify_first_action("rotate_cw", "rotate_cw", False, "within") == "agree"
    assert oc.classify_first_action("rotate_cw", "rotate_ccw", True, "within") == "turn tie"
    assert oc.classify_first_action("rotate_cw", "rotate_ccw", False, "below") == "other turn against a sub-optimal line"
    assert oc.classify_first_action("rotate_cw", "rotate_ccw", False, "within") == "disagree"
    assert oc.classify_first_action("straight", "rotate_ccw", True, "below") == "disagree"


def test_bounds_below_the_synthesis_never_refute(monkeypatch, no_figure):
    rows = [_row("I", 2.0, 2.0), _row("beside DS", 3.0, 4.0, part="rotate_cw", ocp="rotate_ccw", tie=True)]
    monkeypatch.setattr(oc, "partition_solves", _fake_solves(rows))
    out = REGISTRY["partition-ocp"].check(Context(params=DEFAULTS, quick=True, jobs=1))
    m = _methods(out)
    assert m["capture-time"].status is Status.FAILED     # consistent, not confirmed: undecided, never refuted
    assert m["first-action"].status is Status.VERIFIED   # the tie is counted apart, not as a disagreement
    assert "1 turn tie" in m["first-action"].detail
    assert not out.errata


def test_a_bound_above_the_synthesis_refutes_with_a_false_erratum(monkeypatch, no_figure):
    rows = [_row("I", 2.0, 2.0), _row("III", 5.2, 5.0, x=0.3, y=4.0)]
    monkeypatch.setattr(oc, "partition_solves", _fake_solves(rows))
    out = REGISTRY["partition-ocp"].check(Context(params=DEFAULTS, quick=True, jobs=1))
    assert _methods(out)["capture-time"].status is Status.REFUTED
    (e,) = out.errata
    assert e.kind == "false"
    assert e.witness["x"] == 0.3 and e.witness["y"] == 4.0
    assert e.witness["lower_bound_L"] == 5.2 and e.witness["synthesis_V"] == 5.0
    assert e.witness["L_minus_V"] == pytest.approx(0.2) and e.witness["parameters"]["b"] == DEFAULTS.b


def test_all_within_verifies_the_capture_time(monkeypatch, no_figure):
    monkeypatch.setattr(oc, "partition_solves", _fake_solves([_row("I", 2.0, 2.0 + 1e-7), _row("II", 3.0, 3.0)]))
    out = REGISTRY["partition-ocp"].check(Context(params=DEFAULTS, quick=True, jobs=1))
    assert _methods(out)["capture-time"].status is Status.VERIFIED


def test_corrected_claims_are_declared():
    for cid, of in (("partition-ocp-corrected", "partition-ocp"), ("universal-surface-corrected", "universal-surface")):
        c = REGISTRY[cid]
        assert c.corrects == of and c.check is not None and c.expected is Status.VERIFIED
    assert set(REGISTRY["partition-ocp-corrected"].methods) == {"agreement", "later-capture", "first-action",
                                                                 "later-capture-certificate", "corrected-value"}


def test_partition_corrected_decides_and_fails_on_a_perturbed_synthesis():
    rows = oc.classify_rows(_agreeing_rows())
    verdicts = {n: s for n, s, _ in oc.decide_corrected(rows, _CONFIRM)}
    assert verdicts == {"agreement": Status.VERIFIED, "later-capture": Status.VERIFIED, "first-action": Status.VERIFIED}
    # the synthesis' V perturbed upward in Region I: the line no longer forces V there
    broken = [dict(r, synthesis_value=r["synthesis_value"] + 1e-3) if r["stratum"] == "I" else r for r in _agreeing_rows()]
    verdicts = {n: s for n, s, _ in oc.decide_corrected(oc.classify_rows(broken), _CONFIRM)}
    assert verdicts["agreement"] is Status.FAILED
    # V perturbed downward beside the DS (a bound now above V where the statement says none is): a counterexample
    broken = [dict(r, synthesis_value=3.0) if r["stratum"] == "beside DS" else r for r in _agreeing_rows()]
    assert {n: s for n, s, _ in oc.decide_corrected(oc.classify_rows(broken), _CONFIRM)}["agreement"] is Status.REFUTED
    # Region III with a line that only ties V: later capture no longer shown
    broken = [dict(r, ocp_value=5.0, general_T=5.0) if r["stratum"] == "III" else r for r in _agreeing_rows()]
    assert {n: s for n, s, _ in oc.decide_corrected(oc.classify_rows(broken), _CONFIRM)}["later-capture"] is Status.FAILED
    # a first-action disagreement away from a tie
    broken = [dict(r, ocp_action="rotate_cw", general_action="rotate_cw") if r["stratum"] == "I" else r
              for r in _agreeing_rows()]
    assert {n: s for n, s, _ in oc.decide_corrected(oc.classify_rows(broken), _CONFIRM)}["first-action"] is Status.FAILED
    # the scan's outer maximization found a worse line than IPOPT's: agreement undecided
    worse = [dict(_CONFIRM[0], scan_minus_ipopt=-1e-3)]
    assert {n: s for n, s, _ in oc.decide_corrected(rows, worse)}["agreement"] is Status.FAILED


def test_partition_corrected_on_real_solves_with_a_perturbed_value():
    """Two Region I states solved by CasADi: the line forces the synthesis' V; V raised by 1e-3 breaks the agreement."""
    from verify.paper.game import Synthesis
    from verify.paper.ocp import solve_batch
    syn = Synthesis.from_params(DEFAULTS)
    states = [(0.27, 1.12), (-0.076, 1.37)]   # 0.9 TS(0.7) and mirrored 0.9 TS(0.5): Region I
    res = solve_batch(DEFAULTS, states, DEFAULTS.Ve_max, jobs=1)
    F = syn.value([s[0] for s in states], [s[1] for s in states])
    assert list(F.family) == [1, 1]
    rows = [_row("I", r["value"], float(V), part="straight", ocp=r["action"]) | {"general_T": r["general_T"],
            "general_converged": r["general_converged"], "general_action": r["general_action"]}
            for r, V in zip(res, F.V)]
    ok = {n: s for n, s, _ in oc.decide_corrected(oc.classify_rows(rows), _CONFIRM)}
    assert ok["agreement"] is Status.VERIFIED and ok["first-action"] is Status.VERIFIED
    up = [dict(r, synthesis_value=r["synthesis_value"] + 1e-3) for r in rows]
    assert {n: s for n, s, _ in oc.decide_corrected(oc.classify_rows(up), _CONFIRM)}["agreement"] is Status.FAILED


def test_the_witness_of_the_refutation_reproduces():
    """Beside the US at the paper's parameters the evader's best line forces more than the synthesis' V."""
    from verify.paper.game import Synthesis
    from verify.paper.ocp import best_straight_line
    x, y = -0.03, 2.698
    L, _ = best_straight_line(DEFAULTS, x, y, DEFAULTS.Ve_max)
    V = float(Synthesis.from_params(DEFAULTS).value(x, y).V)
    assert oc.classify_bound(L, V) == "above" and L - V > 0.05


def test_universal_surface_corrected_fails_when_no_line_beats_radial_flight(monkeypatch):
    """A broken OCP whose best line is radial flight (value = the printed time): line-beats-radial must fail."""
    p = DEFAULTS

    def radial_only(params, states, speed, jobs=2, **kw):
        return [{"x": x, "y": y, "value": (abs(y) - p.l) / (p.Vp_max - p.Ve_max), "alpha": 0.0, "action": "straight",
                 "general_T": math.inf, "general_converged": False} for x, y in states]
    monkeypatch.setattr(singular_surfaces, "solve_batch", radial_only)
    out = REGISTRY["universal-surface-corrected"].check(Context(params=p, quick=True, jobs=1))
    m = _methods(out)
    assert m["radial-reply"].status is Status.VERIFIED
    assert m["line-beats-radial"].status is Status.FAILED


def test_universal_surface_below_the_printed_value_is_undecided(monkeypatch):
    """universal-surface: bounds at or below the printed US value neither confirm nor refute it (no erratum of the
    OCP's); the exact viscosity argument, which does not use the OCP, still refutes, with its own erratum."""
    p = DEFAULTS

    def radial_only(params, states, speed, jobs=2, **kw):
        return [{"x": x, "y": y, "value": (abs(y) - p.l) / (p.Vp_max - p.Ve_max) - 0.01, "alpha": 0.0,
                 "action": "straight", "general_converged": False} for x, y in states]
    monkeypatch.setattr(singular_surfaces, "solve_batch", radial_only)
    out = REGISTRY["universal-surface"].check(Context(params=p, quick=True, jobs=1))
    assert _methods(out)["evader-optimality-ocp"].status is Status.FAILED
    assert not [e for e in out.errata if "CasADi" in e.detail]
    assert _methods(out)["viscosity-supersolution"].status is Status.REFUTED
    assert [e.detail for e in out.errata] == ["derivations/viscosity.py, re-proven in Arb by verify/paper/certify/viscosity.py"]


def test_a_first_action_disagreement_refutes_with_an_erratum(monkeypatch, no_figure):
    """Opposite turns without a tie at a state whose line forces V: refuted, and (the erratum rule) a false erratum."""
    rows = [_row("II", 3.0, 3.0, part="rotate_cw", ocp="rotate_ccw", x=-1.2, y=0.8)]
    monkeypatch.setattr(oc, "partition_solves", _fake_solves(rows))
    out = REGISTRY["partition-ocp"].check(Context(params=DEFAULTS, quick=True, jobs=1))
    assert _methods(out)["first-action"].status is Status.REFUTED
    assert [e.kind for e in out.errata] == ["false"] and out.errata[0].witness["x"] == -1.2
