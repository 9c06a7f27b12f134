"""The camera model of Section 6: unified projection vs SymPy, ray-traced mirrors, the table check, parameter validation."""
import math

import numpy as np
import pytest
import sympy as sp

from derivations.camera import projection
from derivations.symbols import psi, xi
from verify.paper.image.mirrors import (HyperbolicMirror, ParabolicMirror, fit_scale, fit_xi, hyperbolic_closed_form,
                                  reflection_defects)
from verify.paper.image.projection import (UnifiedCamera, corrected_hyperbolic_parameters, project_points, table_parameters)
from verify.paper.params import ParameterError

RNG = np.random.default_rng(6)


def _ground(n, z0, rmax=15.0):
    r = RNG.uniform(0.01, rmax, n)
    ph = RNG.uniform(-math.pi, math.pi, n)
    return np.column_stack([r * np.sin(ph), r * np.cos(ph), np.full(n, z0)])


# ----- the unified projection -------------------------------------------------------------------
def test_projection_matches_sympy_expression():
    P = projection()
    px, py, pz = P.point
    pts = np.vstack([_ground(5, -0.8), RNG.normal(size=(5, 3)) * [2, 2, 1] - [0, 0, 1]])
    for xv, pv in ((1.0, -0.8), (0.83, 0.67), (0.24, -0.73), (0.0, 1.0)):
        num = project_points(pts, xv, pv)
        for p, img in zip(pts, num):
            if not p[2] < xv * np.linalg.norm(p):
                assert np.isnan(img).all()
                continue
            sub = {px: sp.Rational(repr(float(p[0]))), py: sp.Rational(repr(float(p[1]))), pz: sp.Rational(repr(float(p[2]))),
                   xi: sp.Rational(repr(xv)), psi: sp.Rational(repr(pv))}
            exact = [float(sp.N(e.subs(sub), 30)) for e in P.composed[:2]]
            assert np.allclose(img, exact, rtol=1e-13, atol=1e-15)


def test_polar_coordinates_and_inverse():
    cam = UnifiedCamera.hyperbolic(0.1, 0.3, 0.5)
    x, y = RNG.uniform(-20, 20, 500), RNG.uniform(-20, 20, 500)
    rb, pb = cam.image_polar(x, y)
    assert np.allclose(rb, cam.g(np.hypot(x, y)), rtol=1e-13)
    assert np.allclose(pb, np.arctan2(x, y), atol=1e-13)
    X, Y = cam.state_from_image(*cam.project_state(x, y))
    assert np.allclose(X, x, rtol=1e-9, atol=1e-9) and np.allclose(Y, y, rtol=1e-9, atol=1e-9)
    # outside the image disc there is no preimage
    assert np.isnan(cam.radius_from_image(cam.image_radius_bound * 1.01))
    # reflected image (printed hyperbolic entry with xi + psi < 0): inverse still right, phi_bar = phi + pi
    cr = UnifiedCamera.hyperbolic(2.0, 1.0, 0.5)
    assert cr.k < 0
    X, Y = cr.state_from_image(*cr.project_state(x, y))
    assert np.allclose(X, x, rtol=1e-9, atol=1e-9) and np.allclose(Y, y, rtol=1e-9, atol=1e-9)
    _, pb = cr.image_polar(np.array([0.0]), np.array([1.0]))
    assert abs(abs(pb[0]) - math.pi) < 1e-12


def test_frames_of_section_6_2():
    cam = UnifiedCamera.parabolic(0.1, 0.3, 0.5)
    assert cam.z0 == pytest.approx(-0.8) and cam.xi == 1.0 and cam.psi == pytest.approx(-0.8)


@pytest.mark.parametrize("kwargs, field", [
    (dict(xi=1.2, psi=0.0, z0=-1.0), "xi"), (dict(xi=-0.1, psi=0.0, z0=-1.0), "xi"),
    (dict(xi=0.5, psi=-0.5, z0=-1.0), "psi"), (dict(xi=0.5, psi=0.5, z0=0.0), "z0"),
    (dict(xi=0.5, psi=0.5, z0=float("nan")), "z0"), (dict(xi="1", psi=0.5, z0=-1.0), "xi")])
def test_bad_camera_parameters_rejected(kwargs, field):
    with pytest.raises(ParameterError, match=field):
        UnifiedCamera(**kwargs)


def test_bad_factory_and_mirror_parameters_rejected():
    with pytest.raises(ParameterError, match="d_fv"):
        UnifiedCamera.parabolic(-0.1, 0.3, 0.5)
    with pytest.raises(ParameterError, match="a"):
        UnifiedCamera.hyperbolic(0.1, 0.3, -1.0)
    with pytest.raises(ParameterError, match="psi"):           # printed table at d_fv = 1: xi + psi = 0
        UnifiedCamera.hyperbolic(1.0, 1.0, 0.5)
    with pytest.raises(ParameterError, match="v"):
        HyperbolicMirror.from_focus_vertex(1.0, 0.6)
    with pytest.raises(ParameterError, match="d_fv"):
        ParabolicMirror(0.0)


# ----- ray tracing ------------------------------------------------------------------------------
@pytest.mark.parametrize("mirror, z0", [(ParabolicMirror(0.1), -0.8), (ParabolicMirror(0.7), -2.0),
                                        (HyperbolicMirror.from_table(0.3, 0.1), -0.8),
                                        (HyperbolicMirror.from_focus_vertex(1.0, 0.25), -1.5)])
def test_ray_trace_obeys_the_law_of_reflection(mirror, z0):
    P = _ground(300, z0)
    tr = mirror.trace(P)
    assert tr.ok.all()
    # the mirror point is on the surface, the reflected ray goes to the camera centre, angles equal
    R = np.hypot(tr.mirror_points[:, 0], tr.mirror_points[:, 1])
    assert np.allclose(tr.mirror_points[:, 2], mirror.h(R), atol=1e-14)
    dfx = reflection_defects(mirror, P, tr)
    for key in ("angle_defect", "coplanarity", "aim"):
        assert np.max(dfx[key]) < 1e-10, key
    # the focal property (not used by the trace): the mirror point lies on the line focus - world point
    assert np.max(dfx["focal_line"]) < 1e-10


def test_unified_model_reproduces_ray_trace():
    P = _ground(400, -0.8)
    par = ParabolicMirror(0.1)
    s, rel, _ = fit_scale(project_points(P, *table_parameters("parabolic", 0.1, 0.3)), par.trace(P).image)
    assert rel < 1e-12 and s == pytest.approx(1.0, abs=1e-12)
    hyp = HyperbolicMirror.from_table(0.3, 0.1)
    img = hyp.trace(P).image
    s, rel, _ = fit_scale(project_points(P, *corrected_hyperbolic_parameters(0.1, 0.3)), img)
    assert rel < 1e-12 and s == pytest.approx(1.0, abs=1e-12)
    xf, _ = fit_xi(P, img)
    assert xf == pytest.approx(hyp.xi_exact(), abs=1e-7) and hyp.xi_exact() == pytest.approx(0.3 / math.hypot(0.3, 0.2))
    cf = hyperbolic_closed_form()
    assert cf["identity_residual"] == 0


def test_broken_table_values_are_caught():
    P = _ground(400, -1.5)
    # psi off by a sign, d_fv = 1: the printed entry collapses the image (xi + psi = 0)
    hyp = HyperbolicMirror.from_table(1.0, 1.0)
    xi_p, psi_p = table_parameters("hyperbolic", 1.0, 1.0)
    assert abs(xi_p + psi_p) < 1e-15
    _, rel, _ = fit_scale(project_points(P, xi_p, psi_p), hyp.trace(P).image)
    assert rel > 0.5
    # d_fv read as the focus-to-vertex distance: the printed xi does not fit for any scale
    lit = HyperbolicMirror.from_focus_vertex(0.3, 0.1)
    _, rel, _ = fit_scale(project_points(P, *table_parameters("hyperbolic", 0.1, 0.3)), lit.trace(P).image)
    assert rel > 1e-2
    # a deliberately wrong parabolic xi is caught
    _, rel, _ = fit_scale(project_points(P, 0.9, 0.2 - 0.9), ParabolicMirror(0.1).trace(P).image)
    assert rel > 1e-3


def test_camera_claims_quick(quick_records):
    want = {"observation-6-1": "certified", "proposition-4": "certified"}
    for cid, st in want.items():
        assert quick_records[cid]["status"] == st, cid


def test_image_law_catches_a_wrong_camera():
    """The image-space classifier of commutative-diagram is not vacuous: boundary radii of the wrong camera misclassify."""
    from verify.paper.claims.camera import _image_controls
    from verify.paper.game.partition import Partition
    from verify.paper.game.surfaces import SingularSurfaces
    from verify.paper.params import DEFAULTS
    surf, part = SingularSurfaces.from_params(DEFAULTS), Partition.from_params(DEFAULTS)
    x, y = RNG.uniform(-3, 3, 20000), RNG.uniform(-3, 3, 20000)
    ref = part.classify(x, y)
    right = UnifiedCamera.hyperbolic(0.1, 0.3, 0.5)
    wrong = UnifiedCamera(0.5, right.psi, right.z0)
    xb, yb = right.project_state(x, y)
    live = ~np.isnan(ref.u1)
    _, u1, u2 = _image_controls(right, surf, xb, yb, DEFAULTS.Vp_max)
    assert np.all((u1[live] == ref.u1[live]) & (u2[live] == ref.u2[live]))
    _, u1, u2 = _image_controls(wrong, surf, xb, yb, DEFAULTS.Vp_max)
    assert np.sum((u1[live] != ref.u1[live]) | (u2[live] != ref.u2[live])) > 20


# ----- mirror-table-corrected -------------------------------------------------------------------------------
def test_corrected_table_is_proved_and_traced():
    from verify.paper.claims.camera import corrected_table, table_facts, table_traces
    tab = corrected_table()
    facts = table_facts(tab)
    assert all(v is True for v in facts.values()), facts
    rows, ok = table_traces(tab, np.random.default_rng(1), 120)
    assert ok and all(abs(r["scale"] - 1) < 1e-9 for r in rows)


def test_corrected_check_fails_on_the_printed_hyperbolic_entry():
    """Fed the printed hyperbolic entry, the machinery of mirror-table-corrected disproves it and the traces fail."""
    from derivations.printed import mirror_table as printed_table
    from verify.paper.claims.camera import corrected_table, table_facts, table_traces
    broken = dict(corrected_table(), hyperbolic=printed_table()["hyperbolic"])
    facts = table_facts(broken)
    assert facts["hyperbolic: xi + psi = K at focal length f_c = d"] is False
    _, ok = table_traces(broken, np.random.default_rng(1), 120)
    assert not ok
    # a wrong parabolic entry is disproved too
    d_fv = sp.Symbol("d_fv", positive=True)
    wrong_par = dict(corrected_table(), parabolic=(sp.Integer(1), 2 * d_fv))
    assert table_facts(wrong_par)["parabolic: the orthographic image rho sin a equals (xi+psi) sin a/(xi - cos a)"] is False


def test_mirror_table_refutation_carries_a_false_erratum(tmp_path):
    from verify.paper.params import DEFAULTS
    from verify.core import REGISTRY, Context
    import verify.paper.claims  # noqa: F401
    out = REGISTRY["mirror-table"].check(Context(DEFAULTS, quick=True, figure_dir=tmp_path))
    kinds = {e.kind for e in out.errata}
    assert any(m.status == "refuted" for m in out.methods) and "false" in kinds and {"notation", "typo"} <= kinds
    c = REGISTRY["mirror-table-corrected"]
    assert c.corrects == "mirror-table" and c.certifying == ("sympy-closed-form",)
