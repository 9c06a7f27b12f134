"""The partition's certificates (verify.paper.certify.partition): the polar description of Theorem 3 and Lemma 1's inclusion."""
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp

from derivations.paths import barrier
from verify.paper.certify import inclusion as I
from verify.paper.certify import partition as P
from verify.paper.game.partition import Partition, Region
from verify.paper.params import DEFAULTS, GameParameters


def _classify(params, x, y, speed=None):
    """Partition.classify (floating point) at one state: an independent check of a rigorous witness."""
    return Region(int(Partition.from_params(params, speed).classify(np.array([float(x)]), np.array([float(y)])).region[0]))


# ----- the polar description ----------------------------------------------------------------------------------
def test_polar_description_is_proven_at_the_defaults():
    c = P.polar_description_certificate(DEFAULTS)
    assert c["proven"] and c["verdict"] == "proven" and c["open_barrier"]
    assert c["identities"] and all(v == "proved" for v in c["identities"].values())
    assert c["ts_angle"]["verdict"] is True and c["root_test"]["proven"]
    rec = P.as_record(c, "polar-description-certificate")
    assert rec["kind"] == "point" and rec["verdict"] == "proven" and rec["boxes"] == c["boxes"] > 0


def test_every_identity_is_proven_symbolically():
    assert all(P.polar_identities().values()) and all(I.inclusion_identities().values())


def test_arb_region_is_classify_in_exact_arithmetic():
    """The rigorous predicate and the floating-point classifier agree on random states (away from rounding)."""
    rng = np.random.default_rng(3)
    for p in (DEFAULTS, GameParameters(l=0.3776, b=0.0402, Vp_max=2.9234, Ve_max=0.6621, Ve=0.4638)):
        num = P._num(p)
        part = Partition.from_params(p)
        x, y = rng.uniform(0, 4 * part.surfaces.y_c, (2, 400))
        c = part.classify(x, y)
        got = [P.arb_region(num, float(a), float(b_)) for a, b_ in zip(x, y)]
        keep = ~c.near_boundary
        assert all(g is not None for g in got)
        assert [g for g, k in zip(got, keep) if k] == [int(r) for r, k in zip(c.region, keep) if k]


def test_a_scaled_barrier_radius_is_refuted_with_a_rigorous_witness():
    B = barrier()
    for scale in (sp.Rational(101, 100), sp.Rational(99, 100)):
        c = P.polar_description_certificate(DEFAULTS, root_test=False, barrier_radius=B.radius * scale)
        assert not c["proven"] and c["verdict"] == "refuted"
        w = c["witness"]
        x, y = Fraction(w["x"]), Fraction(w["y"])
        # the witness is a real disagreement: classify (floating point too) gives its side, the claimed r_B the other
        assert (_classify(DEFAULTS, x, y) == Region.REGION_I) == (w["classify"] == "straight")
        assert w["classify"] != w["claimed_polar_description"]


def test_a_moved_barrier_end_is_never_proven():
    B = barrier()
    for mu in (sp.Rational(11, 10), sp.Rational(9, 10)):     # past the TS end towards Q, and back towards the BUP
        end = tuple(a + mu * (e - a) for a, e in zip(B.start, B.end))
        c = P.polar_description_certificate(DEFAULTS, root_test=False, barrier_end=end)
        assert not c["proven"] and c["verdict"] in ("refuted", "undecided")
    assert c["verdict"] == "undecided"        # mu = 9/10: the claimed description needs a TS where there is none
    end = tuple(a + sp.Rational(11, 10) * (e - a) for a, e in zip(B.start, B.end))
    assert P.polar_description_certificate(DEFAULTS, root_test=False, barrier_end=end)["verdict"] == "refuted"


def test_an_exhausted_budget_is_undecided():
    c = P.polar_description_certificate(DEFAULTS, root_test=False, max_boxes=0)
    assert not c["proven"] and c["verdict"] == "undecided" and "budget" in c["reason"]
    c = I.inclusion_range_certificate(DEFAULTS, "0.09", max_boxes=0)
    assert not c["proven"] and c["verdict"] == "undecided" and "budget" in c["reason"]


def test_a_closed_barrier_is_undecided_not_proven():
    closed = GameParameters(l=1.0, b=1.0, Vp_max=1.0, Ve_max=0.8, Ve=0.4)
    c = P.polar_description_certificate(closed, root_test=False)
    assert not c["proven"] and c["verdict"] == "undecided" and "closes" in c["reason"]


def test_polar_description_over_a_box_and_a_box_past_the_closing_boundary():
    rv, rd = P.parameter_box(DEFAULTS, Fraction(1, 50))
    c = P.polar_description_box_certificate(rv, rd, root_test=False)
    assert c["proven"] and c["kind"] == "parameter-box" and c["box"]["rho_v"] == [str(rv[0]), str(rv[1])]
    c = P.polar_description_box_certificate(("0.75", "0.8"), ("0.9", "1.0"), root_test=False)   # closes at (0.8, 1)
    assert not c["proven"] and c["verdict"] == "undecided" and "closes" in c["reason"]


# ----- Lemma 1 -------------------------------------------------------------------------------------------------
def test_lemma_1_is_proven_for_every_pair_of_the_range():
    c = I.inclusion_range_certificate(DEFAULTS, "0.09")
    assert c["proven"] and c["verdict"] == "proven" and c["domain"]["Ve"] == ["9/100", "3/5"]
    assert all(v["verdict"] is True for v in c["certificates"].values())
    assert I.inclusion_certificate(DEFAULTS, 0.5, 0.3)["proven"]


def test_a_reversed_pair_and_a_shrunken_region_are_refuted():
    for V, V2, k in ((0.3, 0.5, 1), (0.5, 0.45, Fraction(9, 10))):
        c = I.inclusion_certificate(DEFAULTS, V, V2, shrink=k)
        assert not c["proven"] and c["verdict"] == "refuted"
        x, y = Fraction(c["witness"]["x"]), Fraction(c["witness"]["y"])
        assert _classify(DEFAULTS, x, y, V) == Region.REGION_I
        assert _classify(DEFAULTS, x / k, y / k, V2) == Region.ROTATE


def test_lemma_1_over_a_parameter_box():
    rv, rd = P.parameter_box(DEFAULTS, Fraction(1, 20))
    c = I.inclusion_box_certificate(rv, rd, "0.15")
    assert c["proven"] and c["kind"] == "parameter-box"
    c = I.inclusion_box_certificate(("0.75", "0.8"), ("0.9", "1.0"), "0.15")
    assert not c["proven"] and "closes" in c["reason"]


def test_the_reduction_facts_need_a_positive_camera_scale():
    facts = P.image_law_reduction({"good": sp.Rational(1, 2), "reflected": sp.Rational(-1, 2)})
    assert facts["xi + psi = 1/2 > 0 for the good camera (exact, printed table)"]
    assert not facts["xi + psi = -1/2 > 0 for the reflected camera (exact, printed table)"]


@pytest.mark.parametrize("width", ["-0.1", "1"])
def test_parameter_box_rejects_a_bad_width(width):
    with pytest.raises(ValueError):
        P.parameter_box(DEFAULTS, width)


def test_arb_region_does_not_decide_on_a_boundary():
    """On the BS line at the defaults (P(S) = (4/5, 3/5), Q = (0, 5/3), X(S) at lambda = 27/80, all rational) g_up (on the
    BS) and g_sw (at X(S)) are exactly 0, so their enclosures straddle the threshold: undecided, never a region; just
    inside the BS it is decided straight, beyond X(S) rotate, as classify says."""
    num = P._num(DEFAULTS)
    PS, Q = (Fraction(4, 5), Fraction(3, 5)), (Fraction(0), Fraction(5, 3))
    pt = lambda m, k=1: tuple(k * ((1 - m) * a + m * q) for a, q in zip(PS, Q))  # noqa: E731
    assert P.arb_region(num, *pt(Fraction(1, 10))) is None
    assert P.arb_region(num, *pt(Fraction(27, 80))) is None
    assert P.arb_region(num, *pt(Fraction(1, 10), Fraction(999, 1000))) == Region.REGION_I
    assert P.arb_region(num, *pt(Fraction(1, 2))) == Region.ROTATE == _classify(DEFAULTS, *pt(Fraction(1, 2)))
