"""Fast paths checked against their fallbacks (issue 27, item 3): a precise fallback must not hide a broken fast path.

Inventory of the fast paths in ``verify/`` with a precise (or other) fallback, what fires the fallback, and who uses it:

1. The roots ``R_phi`` of ``F_phi`` in the dense checks of observation-6-2 (2a, 2c, 2d-all-above-l-sampled) and
   lemma-4 (min-root-vs-TS), :func:`verify.paper.claims.image.roots_outcome`. Fast: NumPy's companion matrix and one
   Newton step (:func:`verify.paper.game.surfaces.quartic_positive_roots`). Fallback: the 60-digit mpmath solve, fired
   where ``R`` is empty, clustered (relative gap ``< 1e-3``, ``phi -> 0``) or where ``min R`` DISAGREES with ``r_TS``
   beyond ``1e-12`` (:func:`~verify.paper.claims.image.root_fallback`). The last one hid any fast path wrong by more than
   ``1e-12``: every verdict then rested on mpmath, and the fault catalogue's ``quartic-root-keeps-negative`` survived it.
   NOW CHECKED: the method ``fast-vs-precise-roots`` (both claims) counts each fallback, fails when the disagreement
   fallback fires at more than :data:`~verify.paper.claims.image.MAX_OFF_TS_FALLBACK` of the angles (measured 0 of
   1232 at --quick, 0 of 8032 at default; 11 clustered at both), and compares the fast roots (not empty or clustered) with mpmath at 47
   (quick) / 128 (default) sampled angles in units of ``eps * cond`` (measured worst 1.41 / 1.44; tolerance 64).
2. Inside that fast path: a tiny leading coefficient (``|c_0| < 1e-6 max |c|``) sends ``quartic_positive_roots`` to
   mpmath. Not a disagreement fallback (it fires on the coefficients alone); at the dense angles it is inside 1. Its
   threshold is not load-bearing (the fresh catalogue's ``fresh-quartic-small-leading-coefficient-threshold`` is
   equivalent, measured against Arb): the companion matrix is as accurate as the float coefficients allow down to
   ``|c_0| / max |c| = 1e-10`` (worst 1.27 eps*cond) and loses roots only below 1.7e-15, inside either threshold.
3. :func:`verify.paper.game.surfaces.smallest_positive_root` (theorem-5-corrected's root test through
   :mod:`verify.paper.claims.appendix`): the same float roots, redone in mpmath where clustered, empty, or fewer than three
   below ``phi = 1e-3``. It fires on conditioning, not on a disagreement with another answer. NOW CHECKED: the method
   ``min-root-vs-arb`` (theorem-5-corrected) compares the returned ``r_phi`` with Arb's isolated roots at every angle
   of the claim's wedge states (134 quick / 412 default; worst 9.5e-15, tolerance 1e-13, a tenth of the 1e-12 band the
   comparison leaves out) and counts the re-solves per reason (13 / 15, all clustered) against a floor measured without
   the trigger: the angles where the float path alone is off Arb beyond the tolerance (13 / 15), each of which must
   have been re-solved. It catches ``fresh-quartic-root-pair-gap-threshold`` (a 1e-6 gap: r_phi off by 2.9e-11 at
   ``phi = 1e-6``, which no status of the dense grid saw).
4. The image law's decision (:meth:`verify.paper.image.strategy.ImageStrategy.decide`, theorem-3, image-robustness,
   image-robustness-corrected): fast table ``g(r_TS(phi))`` by interpolation, the exact bisection where ``r_bar`` is
   within ``table_band`` (4 midpoint table errors) of the tabulated boundary. The fallback is right only if the table
   is within the band everywhere; theorem-3's dense-sampling rows beside the TS all fall back (measured at --quick: 15984 of
   15984 per mirror; 0 of 100192 random states), so a table off by less than the band (wrong, every decision still
   right) reached no status; beyond the band (from about 1.05 bands) dense-sampling sees it. NOW CHECKED: theorem-3's
   ``table-vs-exact-boundary`` compares the table with the exact boundary at 1024 (quick) / 4096 (default) random
   angles per mirror (measured worst 0.94 / 0.98 table errors, both mirrors; failed beyond 2 table errors, half the
   band), reports every row's fallback count and fails when more than
   :data:`~verify.paper.claims.image_strategy.MAX_RANDOM_FALLBACK` of the random states fall back.
5. The structured pursuer OCP (:func:`verify.paper.ocp.solve_structured`, partition-ocp and its corrected form): IPOPT,
   with a bounded 1-D refinement of the closed form where IPOPT raises (``_refine_closed_form``). A fallback on a solver
   failure, not on a disagreement; the solutions are compared with the closed-form scan and the direct OCP in the
   claims. Left alone. The direct OCP (``solve_direct``) drops a failed attempt (``ok = False``) and tries the next guess.
6. The HJI-gradient pursuer (:class:`verify.paper.game.hji.HJIPursuer`, value-hji): the field's controls, another
   strategy where the field is undefined. A domain fallback (not a precise solve); the other helper's branch owns it.
7. The synthesis' Newton inversion (:mod:`verify.paper.game.synthesis`): an unconverged state is ``ok = False`` and gets
   no value from that family (``inf``), not a precise re-solve; the Arb certificates of
   :mod:`verify.paper.certify.reply_values` start from it and say ``no float root`` when the Newton polish fails.
8. Lemma 2's return map (:mod:`verify.paper.game.cycle`): a batch that raises is replayed game by game: the same
   computation, not a fallback to another. The event bisection's scalar path (``Segment._bisect_few``) repeats the
   vectorized IEEE operations.

The tests: at the paper's parameters the method is verified with the counts above; a fast path off by ``1e-10``
relative (which the disagreement fallback used to hide: min-root-vs-TS stays verified) and one off by ``1e-13`` (below
the fallback's threshold, so only the comparison sees it) are caught, as is the catalogue's
``quartic-root-keeps-negative``; and the claim deviates. The same for the image table off by 0.75 bands (theorem-3).
"""
from __future__ import annotations

import sys
import types
from pathlib import Path

import numpy as np
import pytest

import verify.paper.claims  # noqa: F401  (declares the catalogue)
import verify.paper.claims.image as image_claims
from verify.core import REGISTRY, Context, Outcome, Status
from verify.core.rules import deviates, method_deviations
from verify.core.runner import run_one
from verify.paper.claims.image_strategy import table_vs_exact
from verify.paper.fault_catalogue import FAULTS
from verify.paper.game.partition import Partition
from verify.paper.image.strategy import ImageStrategy
from verify.paper.game import surfaces
from verify.paper.params import DEFAULTS as P

REAL = image_claims.quartic_positive_roots


def _run(lemma4: bool = True):
    out = Outcome()
    image_claims.roots_outcome(out, Context(P, quick=True), lemma4=lemma4)
    return {m.name: m for m in out.methods}, out.evidence["fast_vs_precise_roots"]


def _off_by(monkeypatch, rel: float) -> None:
    """A fast path whose roots are off by ``rel`` relative (the precise path untouched)."""
    monkeypatch.setattr(image_claims, "quartic_positive_roots",
                        lambda S, ph, precise=False: REAL(S, ph, precise) if precise else REAL(S, ph) * (1 + rel))


def test_at_the_paper_s_parameters_the_fast_path_agrees_and_the_fallback_is_counted():
    for lemma4 in (True, False):
        m, fb = _run(lemma4)
        f = m["fast-vs-precise-roots"]
        assert f.status is Status.VERIFIED and f.samples == fb["compared"] == 47, f
        assert fb["angles"] == 1232 and fb["fallbacks"] == {"empty": 0, "clustered": 11, "off-TS": 0}, fb
        assert 0 < fb["worst_ratio"] <= 2.0 < image_claims.FAST_ROOT_TOL, fb


def test_a_fast_path_off_below_the_fallback_threshold_is_caught_by_the_comparison(monkeypatch):
    _off_by(monkeypatch, 1e-13)          # below the 1e-12 disagreement test: the fallback does not fire
    m, fb = _run()
    assert fb["fallbacks"]["off-TS"] == 0 and fb["worst_ratio"] > image_claims.FAST_ROOT_TOL, fb
    f = m["fast-vs-precise-roots"]
    assert f.status is Status.FAILED and "disagrees" in f.detail, f


def test_the_catalogue_s_negative_root_fault_no_longer_survives(monkeypatch):
    """``quartic-root-keeps-negative`` (roots in (-1, 0) kept), applied to the real source: at ``Ve`` such a root is
    ``min R_phi``, off ``r_TS``, so the disagreement fallback re-solved it and the dense checks passed; now counted."""
    fault = next(f for f in FAULTS if f["id"] == "quartic-root-keeps-negative")
    src = Path(surfaces.__file__).read_text()
    assert fault["old"] in src
    mod = types.ModuleType("faulty_surfaces")
    monkeypatch.setitem(sys.modules, mod.__name__, mod)
    exec(compile(src.replace(fault["old"], fault["new"]), "faulty_surfaces.py", "exec"), mod.__dict__)
    monkeypatch.setattr(image_claims, "quartic_positive_roots", mod.quartic_positive_roots)
    m, fb = _run(lemma4=False)
    assert fb["fallbacks"]["off-TS"] > image_claims.MAX_OFF_TS_FALLBACK * fb["angles"], fb
    assert m["fast-vs-precise-roots"].status is Status.FAILED
    assert m["2a-nonempty"].status is Status.VERIFIED            # the dense checks themselves still pass (mpmath)
    assert not fault.get("survives")                             # so the catalogue no longer says it survives


def test_a_fast_path_off_by_1e_10_was_hidden_by_the_fallback_and_now_the_claim_deviates(monkeypatch, tmp_path):
    """The fallback alone left the verdict unchanged (it fired at every angle but the clustered ones); the comparison
    fails, and make verify sees it: lemma-4 deviates from its pinned methods."""
    _off_by(monkeypatch, 1e-10)
    rec = run_one("lemma-4", P, True, str(tmp_path))
    methods = {x["name"]: x for x in rec["methods"]}
    assert methods["min-root-vs-TS"]["status"] == "verified"      # what the fallback alone left: the verdict unchanged
    fb = rec["evidence"]["fast_vs_precise_roots"]
    assert fb["fallbacks"]["off-TS"] == fb["angles"] - fb["fallbacks"]["clustered"], fb   # it fired everywhere else
    assert fb["worst_ratio"] > 1e5, fb
    m = methods["fast-vs-precise-roots"]
    assert m["status"] == "failed" and "hides" in m["detail"] and "disagrees" in m["detail"] and m["samples"] == 47, m
    pinned = {n: str(st) for n, st in REGISTRY["lemma-4"].expected_methods_for("quick").items()}
    rec = {**rec, "expected_methods": pinned}
    assert deviates(rec)
    assert ("fast-vs-precise-roots", "failed", "verified") in method_deviations(rec)


# ----- inventory item 4: the image law's g(r_TS) table and its exact fallback (theorem-3) -----------------------------

def _strategy(kind: str = "parabolic"):
    from verify.paper.claims.image_strategy import _cameras
    return ImageStrategy(P, _cameras()[kind][1])


def _table_off(monkeypatch, bands: float) -> None:
    """A table off by ``bands`` times its band (the exact boundary untouched)."""
    real = ImageStrategy.ts_image_radius

    def off(self, phi_, exact=True):
        return real(self, phi_, exact) + (0.0 if exact else bands * self.table_band)
    monkeypatch.setattr(ImageStrategy, "ts_image_radius", off)


def test_the_image_table_is_within_its_band_at_the_paper_s_parameters():
    for kind in ("parabolic", "hyperbolic"):
        t = table_vs_exact(_strategy(kind), 1024, 0)
        assert t["within_tolerance"] and t["worst_over_table_error"] <= 1.0, t


@pytest.mark.parametrize("bands", [0.75])
def test_a_table_off_within_its_band_was_hidden_and_is_now_caught(monkeypatch, bands):
    """Off by 0.75 bands (3 table errors): the fallback covers every decision near the TS, so every decision is still
    right and no row sees the wrong table; the comparison does. (Beyond the band, from about 1.05 bands measured,
    dense-sampling's rows 1e-9 beside the TS already disagree.)"""
    from verify.paper.claims.image_strategy import OFFSET, boundary_states, compare_laws
    _table_off(monkeypatch, bands)
    st = _strategy()
    part = Partition.from_params(P)
    bx, by = boundary_states(part, 2000, OFFSET)["TS"]
    c = compare_laws(st, st.camera, bx, by, part)
    assert c["disagreements"] == 0 and c["exact_fallbacks"] > 0.9 * c["states"], c   # the fallback decided nearly all
    t = table_vs_exact(st, 1024, 0)
    assert not t["within_tolerance"] and t["within_band"], t


def test_theorem_3_deviates_with_a_wrong_table(monkeypatch, tmp_path):
    _table_off(monkeypatch, 0.75)
    rec = run_one("theorem-3", P, True, str(tmp_path))
    m = {x["name"]: x for x in rec["methods"]}
    assert m["dense-sampling"]["status"] == "verified"                       # what the fallback alone left
    assert m["table-vs-exact-boundary"]["status"] == "failed" and m["table-vs-exact-boundary"]["samples"] == 2048
    pinned = {n: str(st) for n, st in REGISTRY["theorem-3"].expected_methods_for("quick").items()}
    rec = {**rec, "expected_methods": pinned}
    assert deviates(rec) and ("table-vs-exact-boundary", "failed", "verified") in method_deviations(rec)


# ----- inventory item 3: smallest_positive_root's 60-digit re-solve (theorem-5-corrected's root test) ------------------

from verify.paper.claims import appendix as appendix_claims  # noqa: E402
from verify.paper.fault_catalogue_fresh import FRESH_FAULTS  # noqa: E402

QUICK = Context(P, quick=True)


def _faulted_surfaces(monkeypatch, fault_id: str):
    """The real ``surfaces.py`` with the fresh catalogue's fault ``fault_id`` applied, as a module."""
    fault = next(f for f in FRESH_FAULTS if f["id"] == fault_id)
    src = Path(surfaces.__file__).read_text()
    assert src.count(fault["old"]) == 1
    mod = types.ModuleType("faulty_surfaces_" + fault_id.replace("-", "_"))
    monkeypatch.setitem(sys.modules, mod.__name__, mod)
    exec(compile(src.replace(fault["old"], fault["new"]), mod.__name__ + ".py", "exec"), mod.__dict__)
    return fault, mod


def _min_root_method():
    out = Outcome()
    cmp = appendix_claims._decide_corrected_law(out, QUICK)
    appendix_claims._min_root_vs_arb_method(out, cmp)
    return {m.name: m for m in out.methods}, out.evidence["min_root_vs_arb"]


def test_the_min_root_is_right_to_the_tolerance_and_the_re_solve_fires_where_the_float_path_is_off():
    m, ev = _min_root_method()
    f = m["min-root-vs-arb"]
    assert f.status is Status.VERIFIED and f.samples == ev["angles"] == 134, f
    # the floor, measured independently of the trigger: the float path alone is off Arb beyond 1e-13 at 13 angles
    assert ev["ill_conditioned"] == 13 and ev["fallbacks"] == {"empty": 0, "few": 0, "clustered": 13,
                                                              "ill-conditioned": 3}, ev
    assert ev["worst_relative_error"] <= 1e-14 < appendix_claims.MIN_ROOT_TOL, ev     # measured 2.2e-15 (10 eps)


def test_arb_reference_agrees_with_the_60_digit_solve():
    S = Partition.from_params(P).surfaces
    for ph in (1e-9, 1e-6, 1e-4, 0.3 * S.phi_TS, 0.9 * S.phi_TS):
        a, b = appendix_claims.arb_positive_roots(S, ph), surfaces.quartic_positive_roots(S, ph, precise=True)
        assert len(a) == len(b) and np.all(np.abs(a - b) <= 4 * np.finfo(float).eps * b), (ph, a, b)


def test_the_pair_gap_threshold_fault_is_equivalent_since_the_conditioning_clause(monkeypatch):
    """fresh-quartic-root-pair-gap-threshold: min-root-vs-arb caught it (the float roots at phi = 1e-6, 1e-5, 1e-4
    kept, off Arb by up to 2.9e-11), then found the gap clause itself missing an ill-conditioned angle at the edge
    parameters p11; since the re-solve also fires on the root's condition number, the gap's threshold changes no
    r_phi: the same angles are re-solved (fewer as clustered, more as ill-conditioned), the same worst error."""
    fault, mod = _faulted_surfaces(monkeypatch, "fresh-quartic-root-pair-gap-threshold")
    m0, ev0 = _min_root_method()
    monkeypatch.setattr(appendix_claims, "smallest_positive_root", mod.smallest_positive_root)
    m, ev = _min_root_method()
    assert m["min-root-vs-arb"].status is m0["min-root-vs-arb"].status is Status.VERIFIED
    assert sum(ev["fallbacks"].values()) == sum(ev0["fallbacks"].values()) and not ev["ill_without_fallback"], ev
    assert ev["fallbacks"]["clustered"] < ev0["fallbacks"]["clustered"]
    assert ev["worst_relative_error"] == ev0["worst_relative_error"]
    assert fault["survives"].startswith("equivalent")


def test_the_conditioning_clause_re_solves_where_the_gap_clause_missed_at_p11():
    """Edge parameters p11 (random0), phi = 1e-4: the pair's relative gap is 1.02e-3, just above the gap clause's
    1e-3, and the float root was off Arb by 5.5e-12 (theorem-5-corrected undecided there); its condition number
    (about 3900) sends it to the 60-digit re-solve."""
    from verify.paper.params import GameParameters
    p = GameParameters(l=1.1979, b=0.612, Vp_max=1.6852, Ve_max=1.0705, Ve=0.5691, q1=(1.351, 3.1329))
    S = Partition.from_params(p).surfaces
    fb: dict = {}
    r = surfaces.smallest_positive_root(S, np.array([1e-4]), fallbacks=fb)[0]
    assert fb == {"ill-conditioned": 1}, fb
    ref = appendix_claims.arb_positive_roots(S, 1e-4)[0]
    assert abs(r - ref) <= appendix_claims.MIN_ROOT_TOL * ref, (r, ref)


def test_a_float_path_never_re_solved_is_caught(monkeypatch):
    """A broken trigger (never re-solve): the ill-conditioned angles are kept."""
    real = appendix_claims.smallest_positive_root

    def never(S, phi_, fallbacks=None):
        phi_ = np.asarray(phi_, float)
        return np.array([surfaces.quartic_positive_roots(S, p)[0] for p in phi_.ravel()]).reshape(phi_.shape)
    monkeypatch.setattr(appendix_claims, "smallest_positive_root", never)
    S = Partition.from_params(P).surfaces
    ev = appendix_claims.min_root_vs_arb(S, S.phi_TS * 10.0 ** -np.arange(3, 10))
    assert not ev["ok"] and ev["fallbacks"] == {"empty": 0, "few": 0, "clustered": 0, "ill-conditioned": 0} \
        and ev["ill_without_fallback"], ev
    assert real is surfaces.smallest_positive_root
