"""Proposition 1's lower-bound rule, its corrected claim's decisions, and Theorem 2's conclusion (synthetic rows)."""
import verify.paper.claims  # noqa: F401  (registers the claims and their checks)
from verify.paper.claims.cycle import conclusion_verdict
from verify.paper.claims.proposition1 import LINE_TOL, bracket_verdicts, line_bound_verdict
from verify.core import REGISTRY as R
from verify.core import Status


def test_lower_bound_counts_one_way():
    J = 3.0025162
    assert line_bound_verdict(J, J) == "agree"
    assert line_bound_verdict(J, J + 0.5 * LINE_TOL * (1 + J)) == "agree"
    # the Region II state of proposition-1: the best line forces less than J: consistent, not a confirmation
    assert line_bound_verdict(J, 2.9974370) == "below"
    # only a line forcing more than J contradicts J = V
    assert line_bound_verdict(J, J + 2 * LINE_TOL * (1 + J)) == "above"


def _row(J, lower, upper, hji=None, bar=None, family="I"):
    return {"J": J, "lower": lower, "upper": upper, "hji": hji, "hji_error": bar, "family": family, "x": 1.0, "y": 1.0}


GOOD = [_row(0.6691936, 0.6691936, 0.669195, 0.66795, 0.0031), _row(3.16412, 3.16412, 3.16423, 3.1593, 0.0168, "II"),
        _row(2.29962, 2.25406, 2.30011, 2.29940, 0.0026, "II")]     # beside the DS: the line falls short


def test_bracket_on_good_rows_verifies():
    d = bracket_verdicts(GOOD, LINE_TOL, 0.02)
    assert d["lower"][0] is Status.VERIFIED and len(d["lower"][1]["below"]) == 1
    assert d["upper"][0] is Status.VERIFIED and d["hji"][0] is Status.VERIFIED
    assert len(d["decided_equal"]) == 2 and max(d["widths"]) < 1e-3


def test_j_below_the_lower_bound_in_region_i_is_caught():
    broken = [dict(r) for r in GOOD]
    broken[0]["J"] -= 0.01          # J perturbed below the straight line's lower bound
    assert bracket_verdicts(broken, LINE_TOL, 0.02)["lower"][0] is Status.REFUTED


def test_upper_side_undecided_not_refuted():
    rows = GOOD + [_row(3.194008, 3.194008, 3.2148, 3.1912, 0.028, "II")]   # U - J = 0.021 > 2 dt
    assert bracket_verdicts(rows, LINE_TOL, 0.02)["upper"][0] is Status.FAILED
    rows = GOOD + [_row(3.194008, 3.194008, 3.10, 3.1912, 0.028, "II")]     # U < J: an upper estimate refutes nothing
    assert bracket_verdicts(rows, LINE_TOL, 0.02)["upper"][0] is Status.VERIFIED


def test_hji_beyond_three_bars_refutes():
    rows = GOOD + [_row(1.0, 1.0, 1.0, 1.1, 0.01)]
    assert bracket_verdicts(rows, LINE_TOL, 0.02)["hji"][0] is Status.REFUTED


def test_corrected_claim_is_declared():
    c = R["proposition-1-corrected"]
    assert c.corrects == "proposition-1"
    assert set(c.methods) == {"lower-bound-lines", "upper-bound-feedback", "hji-within-bars"}


def test_theorem_2_conclusion_needs_an_uncaptured_witness():
    inst = {"captured": False, "ended_by": "t_max", "min_distance_over_l": 1.056, "periods": 200}
    fixed = {"captured": True, "capture_time": 0.978}
    assert conclusion_verdict(True, inst, fixed)[0] is Status.VERIFIED
    caught = {**inst, "captured": True, "ended_by": "captured"}          # a broken witness
    assert conclusion_verdict(True, caught, fixed)[0] is Status.FAILED
    assert conclusion_verdict(True, inst, {"captured": False, "capture_time": None})[0] is Status.FAILED
    assert conclusion_verdict(True, None, None)[0] is Status.FAILED
    assert conclusion_verdict(False, inst, fixed)[0] is Status.REFUTED
