"""The rigorous witnesses of mirror-table (ray trace in Arb) and image-robustness (the band of Region III at the US)."""
import sympy as sp

from verify.paper.certify.mirror import hyperbolic_witness
from verify.paper.certify.stall import us_band_certificate
from verify.paper.params import DEFAULTS, GameParameters


def test_printed_hyperbolic_entry_has_a_rigorous_witness():
    w = hyperbolic_witness()
    assert w["decided"]
    assert w["literal_reading"]["decided"] and w["literal_reading"]["relative_ratio_gap"] > 0.1
    assert w["sign_reading"]["decided"]
    assert w["record"]["verdict"] == "proven" and w["record"]["kind"] == "witness"


def test_corrected_entry_gives_no_sign_witness():
    # the corrected entry (mirror-table-corrected) reproduces the traced image with scale 1: no sign flip to find
    corrected = lambda d, p: (d / sp.sqrt(d**2 + 4 * p**2), d * (2 * p - 1) / sp.sqrt(d**2 + 4 * p**2))  # noqa: E731
    w = hyperbolic_witness(entry=corrected)
    assert not w["sign_reading"]["decided"]
    assert not w["decided"]


def test_us_band_is_region_iii_and_holds_the_state():
    c = us_band_certificate(DEFAULTS, (0.001, 3.0))
    assert c["proven"] and c["witness_in_band"]
    # the band starts just above y_c = l / rho_v: the TS leaves the axis there
    assert 1 < c["R1_float"] / DEFAULTS.y_c < 1 + 1e-3
    # a point below y_c is not in the band
    assert not us_band_certificate(DEFAULTS, (0.001, 1.5))["witness_in_band"]
    # the band follows the witness's angle, and the symmetry y -> -y (the robot driving backward)
    assert us_band_certificate(DEFAULTS, (0.5, 3.0))["witness_in_band"]
    assert us_band_certificate(DEFAULTS, (0.0311, -4.03))["witness_in_band"]


def test_us_band_refused_when_the_barrier_closes():
    p = GameParameters(l=1.0, b=1.0, Vp_max=1.0, Ve_max=0.9, Ve=0.3)
    assert p.barrier_closes
    c = us_band_certificate(p)
    assert not c["proven"] and "barrier closes" in c["reason"]


def test_to_fmpq_takes_numpy_floats_at_their_shortest_decimal():
    import numpy as np
    from flint import fmpq

    from verify.prover import to_fmpq
    assert to_fmpq(np.float64(0.1)) == fmpq(1, 10)
    assert to_fmpq(0.1) == fmpq(1, 10)
