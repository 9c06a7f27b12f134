"""Regression tests for the defects of issue 11 ("sound at every parameter"): each reproduces the defect first."""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from verify.cli import main
from verify.paper.game import Partition, Synthesis
from verify.paper.params import DEFAULTS, GameParameters, ParameterError
from verify.core import Context, Outcome
from verify.core.runner import RunConfig, run_claims, run_one

from test_registry import fake  # noqa: F401  (the fake registry fixture)
from verify.core.io import ROOT


def _params(**kw):
    return GameParameters(**{**dict(l=1.0, b=0.75, Vp_max=1.0, Ve_max=0.6, Ve=0.3, q1=DEFAULTS.q1), **kw})


def test_lemma_11_is_exact_at_float_parameters():
    """Defect 2: a 50-digit comparison of float-substituted expressions refuted a true identity (b = 0.999)."""
    rec = run_one("lemma-11", _params(b=0.999, Ve_max=0.5, Ve=0.25, q1=(0.9, 0.9)), True, None)   # no figures: the defect was in the verdict
    assert rec["status"] == "certified", rec["methods"]


def test_table_1_is_skipped_with_a_closed_barrier():
    """Defect 3: Ve_max = 0.95 closes the barrier; table-1 crashed in the synthesis instead of skipping."""
    rec = run_one("table-1", _params(Ve_max=0.95, Ve=0.5), True, None)   # no figures: the defect was in the verdict
    assert rec["status"] == "skipped" and "barrier closes" in rec["skip_reason"]


def test_theorem_5_at_a_slow_evader():
    """Defect 4: at Ve_max = 0.1 the extra-root wedge is thinner than the uniform angle grid (phi* ~ 2e-3): the
    check crashed formatting phi* = None. The log-spaced angles find it."""
    rec = run_one("theorem-5", _params(Ve_max=0.1, Ve=0.05), True, None)   # no figures: the defect was in the verdict
    assert rec["status"] == "refuted", rec.get("error")
    assert rec["evidence"]["extra_roots"]["phi_star"] is not None
    for ex in rec["evidence"]["counterexamples"]:
        assert len(ex["roots_of_F_phi"]) == 3


@pytest.mark.parametrize("blob", ["[]", "{}", '{"payload": {}, "digest": "x"}', "null"])
def test_a_damaged_cache_file_is_recomputed(fake, tmp_path, blob):  # noqa: F811
    """Defect 6: a cache file that is JSON but not a record broke every later run."""
    cfg = RunConfig(params=DEFAULTS, ids=("a",), jobs=1, cache_dir=tmp_path / "cache", figure_dir=tmp_path, progress=False)
    first_status = run_claims(cfg)["claims"]["a"]["status"]
    (path,) = (tmp_path / "cache" / "claims").glob("*.json")
    path.write_text(blob)
    res = run_claims(cfg)
    assert res["claims"]["a"]["cached"] is False and res["claims"]["a"]["status"] == first_status


def test_a_forged_cached_status_is_not_reported(fake, tmp_path):  # noqa: F811
    cfg = RunConfig(params=DEFAULTS, ids=("a",), jobs=1, cache_dir=tmp_path / "cache", figure_dir=tmp_path, progress=False)
    first_status = run_claims(cfg)["claims"]["a"]["status"]
    (path,) = (tmp_path / "cache" / "claims").glob("*.json")
    blob = json.loads(path.read_text())
    blob["payload"]["status"] = "refuted" if first_status != "refuted" else "certified"   # hand-edited, old digest
    path.write_text(json.dumps(blob))
    res = run_claims(cfg)
    assert res["claims"]["a"]["cached"] is False and res["claims"]["a"]["status"] == first_status
    assert run_claims(cfg)["claims"]["a"]["cached"] is True    # and an honest record is still reused


def test_unwritable_json_is_refused_before_the_run(capsys):
    """Defect 7: --json to an unwritable place failed with a traceback after the whole run."""
    assert main(["--only", "eq-1", "--json", "/proc/no-such-dir/r.json"]) == 2
    assert "--json" in capsys.readouterr().err


def test_non_utf8_and_inline_table_parameter_files(tmp_path):
    """Defect 8: a non-UTF-8 file and q1 as an inline table gave tracebacks."""
    bad = tmp_path / "latin1.toml"
    bad.write_bytes(b"b = 0.5\n# caf\xe9\n")
    with pytest.raises(ParameterError, match="UTF-8"):
        GameParameters.from_toml(bad)
    inline = tmp_path / "inline.toml"
    inline.write_text("q1 = {x = 2, y = 2}\n")
    with pytest.raises(ParameterError, match="q1"):
        GameParameters.from_toml(inline)


@pytest.mark.parametrize("jobs", ["0", "1000"])
def test_jobs_is_bounded(jobs, capsys):
    """Defect 9: --jobs had no upper bound."""
    assert main(["--only", "eq-1", "--jobs", jobs]) == 2
    assert "--jobs" in capsys.readouterr().err


def test_jobs_reaches_the_checks(monkeypatch, tmp_path):
    """Defect 9: --jobs 1 still forked 2 workers inside checks (solve_batch(..., jobs=2))."""
    seen = {}
    import verify.paper.claims.proposition1 as s5

    def spy(p, states, speed, jobs=2, **kw):
        seen["jobs"] = jobs
        raise RuntimeError("stop here")
    monkeypatch.setattr(s5, "solve_batch", spy)
    run_one("proposition-1", DEFAULTS, True, str(tmp_path), jobs=1)
    assert seen["jobs"] == 1
    assert Context(params=DEFAULTS, jobs=3).jobs == 3


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_states_are_rejected(bad):
    """Defect 11: classify mapped nan and inf to Region III with controls; Synthesis.value failed with a scipy message."""
    with pytest.raises(ValueError, match="finite"):
        Partition.from_params(DEFAULTS).classify([1.5, bad], [1.0, 2.0])
    with pytest.raises(ValueError, match="finite"):
        Synthesis.from_params(DEFAULTS).value([1.5, 2.0], [bad, 2.0])


def test_two_runs_cannot_write_one_json(tmp_path, capsys):
    """Defect 10: two concurrent runs to the same --json both exited 0 and one run's results were lost."""
    from verify.cli import _json_lock
    target = tmp_path / "r.json"
    held = _json_lock(target)
    try:
        assert held
        assert main(["--only", "eq-1", "--json", str(target)]) == 2
        assert "another run" in capsys.readouterr().err
        assert not target.exists()
    finally:
        held.close()
    assert main(["--only", "eq-1", "--json", str(target), "--no-cache"]) == 0 and target.exists()


def _descendants(pid: int) -> set[int]:
    """Pids of all live descendants of ``pid`` (from /proc)."""
    parents = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                parents[int(d.name)] = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                pass
    out, frontier = set(), {pid}
    while frontier:
        frontier = {c for c, p in parents.items() if p in frontier} - out
        out |= frontier
    return out


def _alive(pid: int) -> bool:
    try:
        return (Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
def test_sigterm_leaves_no_workers_behind(tmp_path):
    """Defect 9: after SIGTERM the forked workers were orphaned and kept computing."""
    import os
    import signal
    import subprocess
    import sys
    import time
    proc = subprocess.Popen([sys.executable, "-m", "verify", "--only", "partition-ocp", "lemma-2", "--no-cache",
                             "--jobs", "2", "--json", str(tmp_path / "r.json")], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    kids: set[int] = set()
    deadline = time.time() + 60
    while time.time() < deadline and len(kids) < 2:
        time.sleep(0.5)
        kids = _descendants(proc.pid)
    assert len(kids) >= 2, "the run never started its workers"
    os.kill(proc.pid, signal.SIGTERM)
    proc.wait(timeout=30)
    deadline = time.time() + 15
    while time.time() < deadline and any(_alive(k) for k in kids):
        time.sleep(0.5)
    assert not [k for k in kids if _alive(k)]


def test_theorem_1_uses_q1_where_it_fits():
    from verify.paper.claims.section5 import theorem_1_scenario
    q, how = theorem_1_scenario(DEFAULTS)
    assert q == tuple(DEFAULTS.q1) and "given q1" in how


@pytest.mark.slow
def test_theorem_1_searches_a_scenario_and_never_counts_nan_as_refuted():
    """Defect 5: at b = 0.3, Ve_max = 0.95, Ve = 0.9 the paper's q1 is not in R_S' - R_S (the statement said nothing
    there), the solve_ivp cross-check returned nan and was counted as refuted, and the check ran for minutes."""
    p = _params(b=0.3, Ve_max=0.95, Ve=0.9)
    rec = run_one("theorem-1", p, True, None)   # no figures: the defect was in the verdict
    ev = rec["evidence"]
    assert ev["scenario_start"] != list(p.q1) and "not in R_S' - R_S" in ev["scenario"]
    q = ev["scenario_start"]
    assert Partition.from_params(p, p.Ve).classify(*q).straight and not Partition.from_params(p).classify(*q).straight
    methods = {m["name"]: m for m in rec["methods"]}
    assert methods["exact-simulation"]["status"] == "verified"
    ref = ev.get("solve_ivp_reference", {})
    finite = [isinstance(ref.get(k), float) and np.isfinite(ref[k]) for k in ("pi_ve", "pi_vmax")]  # nan is stored as null
    if not all(finite):
        assert methods["independent-integration"]["status"] in ("failed", "skipped")


def test_ocp_multipliers_skip_ties_and_states_off_the_synthesis():
    """Edge file p01 (b = 0.999): a Region II state where the pursuer's two turns tie against the evader's best line
    (its multiplier is one branch's, not grad V) refuted the adjoint claim; such states are excluded with the reason."""
    from verify.paper.claims.strategies import costate_outcome
    from verify.core import Outcome, Status
    out = Outcome()
    costate_outcome(out, Context(params=_params(b=0.999, Ve_max=0.5, Ve=0.25, q1=(0.9, 0.9)), quick=True, jobs=1))
    (m,) = out.methods
    ev = out.evidence["ocp_multipliers"]
    assert m.status is Status.VERIFIED, m.detail
    assert ev["excluded"] and all(e["reason"] for e in ev["excluded"])
    assert {r["family"] for r in ev["states"]} == {1, 3}


def test_the_pursuit_law_control_holds_as_briefly_as_the_plays_it_guards():
    """Edge file p03 (b = 0.05 l): value-bounds ended in error because its positive control of the pursuit law held
    each control for 0.02 (0.4 rad of turn): from (3, -0.5) l the motionless evader was never captured. With the plays'
    rotation-limited hold every start is captured, each within the time a straight chase from 3.1 l needs plus a half
    turn (test_sampled_holds_are_short_enough_for_a_narrow_robot shows the 0.02 hold missing such games)."""
    from verify.paper.claims.value import pursuit_law_control
    p = _params(b=0.05, q1=(0.8363, 0.6261))
    rec = pursuit_law_control(p)
    assert rec["passed"] and max(rec["capture_times"]) < 3.1 * p.l / p.Vp_max + math.pi * p.b / p.Vp_max

def test_eq_9_characteristics_are_skipped_where_the_ts_is_empty():
    """Edge files p04/p06 (the barrier closes, s_c > S): the characteristics method sampled s outside (s_c, S), none
    switched on the TS, and a true formula was refuted (at the paper's parameters it is verified:
    tests/pipeline/test_quick_records.py)."""
    rec = run_one("eq-9", _params(Ve_max=0.95, Ve=0.5), True, None)   # no figures: the defect was in the verdict
    methods = {m["name"]: m for m in rec["methods"]}
    assert methods["characteristics"]["status"] == "skipped" and "empty" in methods["characteristics"]["detail"]
    assert rec["status"] == "certified", rec["methods"]


@pytest.mark.slow
def test_partition_ocp_at_a_short_ts(tmp_path):
    """Edge files p07/p08 (a TS shorter than the strata's margins) ended partition-ocp in error; p09 (l = 5: the
    figure's states were inside the disc) did too, and is now the paper's game itself (the checks see the game in units
    of l and Vp_max: tests/paper/test_scale.py). At the given parameters only (``variants=False``, as in the atlas):
    the defects were theirs, not those of the parameter sets the check adds."""
    rec = run_one("partition-ocp", _params(b=1.0, Ve_max=0.78, Ve=0.4, q1=(0.9, 0.7)), True, str(tmp_path), variants=False)
    assert rec["status"] in ("verified", "refuted", "failed"), rec.get("error")


def test_sampled_holds_are_short_enough_for_a_narrow_robot():
    """Edge file p03 (b = 0.05 l): value-bounds' upper bound failed at 9 of 40 states because a 0.02 hold turns the
    pursuer 0.4 rad, the held rotation overshoots and the loop chatters. With the rotation-limited hold pure pursuit
    captures from all five of those states; with the 0.02 hold it captured from one."""
    from verify.paper.game import EvaderStrategy, PursuitStrategy
    from verify.paper.game.play import play_sampled, reduced_evader, rotation_limited_hold
    p = _params(b=0.05, q1=(0.8363, 0.6261))
    assert rotation_limited_hold(DEFAULTS, 0.01) == 0.01 and rotation_limited_hold(p, 0.02) == pytest.approx(0.005)
    ev = reduced_evader(EvaderStrategy(p, p.Ve_max).direction)
    x, y = np.array([0.25, 1.25, 0.25, 2.25, 1.5]), np.array([1.25, 0.75, 1.75, 1.75, 0.05])
    coarse = play_sampled(p, PursuitStrategy(p).controls, ev, x, y, p.Ve_max, dt=0.02, t_max=20.0)
    fine = play_sampled(p, PursuitStrategy(p).controls, ev, x, y, p.Ve_max, dt=rotation_limited_hold(p, 0.02), t_max=20.0)
    assert np.isfinite(fine.capture_time).all() and np.isfinite(coarse.capture_time).sum() <= 1


def test_table_1_region_iii_characteristics_beaten_by_the_straight_path():
    """Edge file p07 (barrier just open, rho_v = 0.78, rho_d = 1): Region III characteristics from the US just above y_c
    dip into Region I near (0, y_c), where the straight path is shorter; 26 such samples were counted as disagreements
    and table-1 was refuted. They are dominated, as Region II's beyond the BS, and counted as such."""
    rec = run_one("table-1", _params(b=1.0, Ve_max=0.78, Ve=0.4, q1=(0.9, 0.7)), True, None)   # no figures: the defect was in the verdict
    methods = {m["name"]: m["status"] for m in rec["methods"]}
    assert methods["characteristics-vs-partition"] == "verified", rec["methods"]
    ev = rec["evidence"]
    assert ev["rotating_samples_inside_Region_I_beaten_by_the_straight_path"]["III"] > 0
    assert all(v["disagree"] == 0 for v in ev["samples_and_disagreements"].values())


def test_an_image_law_calling_capture_one_ulp_outside_the_circle_is_capture():
    """Edge file p08 (Ve_max = 0.1): through the parabolic mirror the image law says captured at |q| = l (1 + 2e-16),
    the simulator ended those games as undefined and theorem-3's closed loop was refuted; the capture times agree."""
    from verify.paper.claims.image_strategy import _cameras, _image_endings
    from verify.paper.game.play import Match, simulate_matches
    from verify.paper.game.strategies import EvaderStrategy, PartitionStrategy
    from verify.paper.image.strategy import ImageStrategy
    p = _params(Ve_max=0.1, Ve=0.05, q1=(0.8363, 0.6261))
    X, Y = np.array([-0.13009180248653507, -0.2354394480016943]), np.array([2.841751205097122, 2.312065413389156])
    gam = EvaderStrategy(p, p.Ve_max)
    ref, img = simulate_matches(p, [Match(PartitionStrategy(p, p.Ve_max), gam, X, Y),
                                    Match(ImageStrategy(p, _cameras()["parabolic"][1]), gam, X, Y)])
    ended, T, on_circle = _image_endings(img, p.l)
    assert list(img.ended_by) == ["undefined", "undefined"] and on_circle == 2   # the defect, reproduced
    assert list(ended) == list(ref.ended_by) == ["captured", "captured"]
    assert np.array_equal(T, ref.capture_time)


@pytest.mark.slow
def test_corollary_1_is_decided_by_faster_starts_not_by_the_proofs_construction(tmp_path):
    """Edge files p08 and p10: corollary-1 was refuted at p08 because the proof's Omega (the play stays in R_S' - R_S)
    is empty there although Pi_P(Ve) is strictly faster from every start of the band, and at p10 because 14 uniform
    starts of the degrading-evader runs missed the thin band (an existence statement is not refuted by missing it)."""
    p08 = _params(Ve_max=0.1, Ve=0.05, q1=(0.8363, 0.6261))
    rec = run_one("corollary-1", p08, True, None)   # no figures: the defect was in the verdict
    assert rec["status"] == "verified", rec["methods"]
    m = {x["name"]: x for x in rec["methods"]}
    assert "proof's Omega is empty" in m["exact-simulation-area"]["detail"]
    assert all(r["area_omega_x4"] == 0 < r["area_faster_x4"] for r in rec["evidence"]["speeds"])
    p10 = _params(b=0.3, Ve_max=0.95, Ve=0.9, q1=(1.2, 0.4))
    assert _degrading_evader_status(p10, tmp_path) in ("verified", "skipped")


def _degrading_evader_status(p, tmp_path) -> str:
    """corollary-1's ``degrading-evader`` method alone, on the game in the units the runner hands the checks."""
    from verify.paper.claims.section5 import _degrading_evader
    out = Outcome()
    _degrading_evader(out, p.canonical(), Context(params=p.canonical(), quick=True, jobs=1, figure_dir=tmp_path))
    (m,) = [m for m in out.methods if m.name == "degrading-evader"]
    return str(m.status)


def test_the_mirror_check_stops_where_the_tube_reaches_a_far_edge():
    """Edge files p08, p12 (slow evaders, long horizons): the quarter and the whole plane differed by 1.1 in T after the
    tube reached the outer edges, whose extrapolation differs between the two domains, and hji-convergence failed;
    before that time they agree to 1.4e-5. The cut-off is the earliest first-reach time on an outer edge."""
    from verify.paper.game.hji import CaptureTimeField, GridSpec

    def field(T, domain):
        spec = GridSpec(l=1.0, b=0.75, Vp=1.0, speed=0.6, h=0.5, x_max=2.0, y_max=2.5, horizon=3.0, snapshot=0.5,
                        domain=domain)
        return CaptureTimeField(spec, np.arange(T.shape[0]) * 0.5, np.arange(T.shape[1]) * 0.5, T, 0.0)
    T = np.full((5, 6), np.inf)
    T[1:3, 1:3] = [[0.5, 1.0], [1.5, 2.0]]
    assert field(T, "quarter").far_edge_first_reach() == np.inf   # never reached: nothing cut (the paper's parameters)
    T[-1, 2], T[0, 0] = 3.0, 0.1                                     # the low edges are the mirror axes: not far edges
    assert field(T, "quarter").far_edge_first_reach() == 3.0
    assert field(T, "full").far_edge_first_reach() == 0.1


def test_an_undefined_heading_inside_an_integrated_step_is_rejected_not_raised(tmp_path):
    """Edge file p13: a Runge-Kutta stage after a nan heading (the synthesis undefined at a trial state) reached the
    classifier as a nan state, which it rightly rejects (defect 11): corollary-1 ended in error. The stage now has no
    feedback, the step is rejected and retried shorter (a nan error no longer makes the step size nan)."""
    p = GameParameters(l=1.6804, b=1.3699, Vp_max=1.4117, Ve_max=0.6959, Ve=0.6789, q1=(1.2847, 2.9676))
    assert _degrading_evader_status(p, tmp_path) in ("verified", "skipped")   # the method alone: it raised



def test_theorem_1_scenario_avoids_plays_that_slide_on_the_us():
    """Edge file p07: the searched scenario of most time saved had Pi_P(Ve_max) land on the US and slide along it,
    which solve_ivp (no sliding mode) chatters through: independent-integration ended undecided. Among the best
    starts the search now takes one whose plays stay off the US, and the two integrators agree."""
    rec = run_one("theorem-1", _params(b=1.0, Ve_max=0.78, Ve=0.4, q1=(0.9, 0.7)), True, None)   # no figures: the defect was in the verdict
    m = {x["name"]: x for x in rec["methods"]}
    assert m["independent-integration"]["status"] == "verified", m["independent-integration"]["detail"]
    assert "do not slide along a US" in rec["evidence"]["scenario"]
