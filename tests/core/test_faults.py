"""The fault-injection harness (``make faults``): its catalogue applies to this tree, and a small sample runs.

The full catalogue takes tens of minutes (``make faults``); ``make test`` runs three pipeline runs: the baseline and
two faults, each restricted to the claims that decide them.
"""
import json
import subprocess
import sys

import pytest

from verify.paper import faults
from verify.core.io import ROOT

#: the module families the issue asks to cover
FAMILIES = {"derivations", "partition", "surfaces", "synthesis", "simulator", "strategies", "ocp", "camera", "certify",
            "registry"}


def test_the_catalogue_is_large_and_covers_every_deciding_module():
    assert len(faults.FAULTS) >= 40
    assert FAMILIES <= {f.module for f in faults.FAULTS}
    assert len({f.id for f in faults.FAULTS}) == len(faults.FAULTS)


def test_the_fresh_faults_are_thirty_of_the_six_blind_spot_kinds_and_rated_apart():
    # issue 27, item 7: written without reading the checks; their rate is reported apart (faults.json by_batch)
    fresh = [f for f in faults.FAULTS if f.batch == "fresh-27"]
    kinds = {"wrong-hypothesis", "smaller-domain", "fast-path", "symmetry", "loop", "weakening"}
    assert len(fresh) == 30 and {f.kind for f in fresh} == kinds
    assert all(sum(f.kind == k for f in fresh) == 5 for k in kinds)
    assert all(not f.batch for f in faults.FAULTS if f not in fresh)


@pytest.mark.parametrize("fault", faults.FAULTS, ids=lambda f: f.id)
def test_every_fault_applies_exactly_once_and_compiles(fault):
    text = (ROOT / fault.path).read_text(encoding="utf-8")
    changed = fault.apply_to(text)
    assert changed != text
    compile(changed, fault.path, "exec")
    assert fault.kind and fault.note


def test_a_stale_snippet_is_refused():
    f = faults.Fault("stale", "certify", "verify/prover/arb.py", "this text is not in the prover", "x", "logic", "n")
    with pytest.raises(faults.FaultError, match="occurs 0 times"):
        f.apply_to((ROOT / f.path).read_text())


@pytest.mark.slow
def test_the_sample_is_detected_and_the_baseline_is_clean(tmp_path):
    # a prover accepting slightly negative lower bounds (caught by its negative control: lemma-3 becomes error) and a
    # status rule that calls a claim certified when any method certified (caught by the rules' self-test before any
    # claim runs; lemma-6 is the cheapest claim to run)
    sample = [f for f in faults.FAULTS if f.id in ("prover-accepts-negative-bounds", "summarize-any-certified")]
    assert len(sample) == 2
    # every claim of the two for each fault (the selection by coverage is the command line's test, below)
    doc = faults.run_faults(sample, jobs=1, progress=False, only_claims=("lemma-3", "lemma-6"), select=False)
    assert doc["valid"] and doc["baseline"]["outcome"] == "survived", doc.get("reason")
    assert doc["total"] == 2 and doc["detected"] == 2, json.dumps(doc["faults"], indent=1)[:3000]
    caught = {r["id"]: r["caught_by"] for r in doc["faults"]}
    assert any("negative control" in c for c in caught["prover-accepts-negative-bounds"])
    assert any("rule is broken" in c for c in caught["summarize-any-certified"])
    assert doc["by_module"]["certify"]["rate"] == 1.0


def test_the_command_line_rejects_an_unknown_fault():
    proc = subprocess.run([sys.executable, "-m", "verify.paper.faults", "--only", "no-such-fault"], capture_output=True,
                          text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 2, proc.stderr   # usage, as every other refused option
    assert "--only" in proc.stderr and "'no-such-fault'" in proc.stderr and "Traceback" not in proc.stderr


def test_the_command_line_runs_the_baseline_and_a_fault(tmp_path):
    """``python -m verify.paper.faults``: the probe is started by the module's real name (not ``__main__``), so the
    unmodified tree's baseline completes and is clean."""
    out = tmp_path / "faults.json"
    proc = subprocess.run([sys.executable, "-m", "verify.paper.faults", "--only", "summarize-any-certified",
                           "--claims", "lemma-6", "--jobs", "1", "--json", str(out)], capture_output=True, text=True,
                          cwd=ROOT, timeout=300)
    doc = json.loads(out.read_text())
    assert doc["valid"] and doc["baseline"]["outcome"] == "survived", (proc.stderr[-2000:], doc)
    assert doc["total"] == 1 and doc["faults"][0]["id"] == "summarize-any-certified"
    # the claims it ran were chosen by the coverage map (lemma-6's run executes the status rule) and it was caught
    assert doc["selection"]["claims"] == 1 and doc["faults"][0]["claims_run"] == ["lemma-6"], doc["selection"]
    assert doc["faults"][0]["outcome"] == "detected" and doc["by_batch"]["catalogue"]["detected"] == 1


def test_the_probes_share_derivations_only_where_a_fault_leaves_their_code_alone(tmp_path):
    """The probes run without the cache but share one cache of derivations per harness run (``VERIFY_PURE_CACHE``),
    keyed by the derivation's code in the probe's own tree: a fault in a derivation (or anything it imports) changes
    the key, so that probe derives afresh; a fault elsewhere leaves it, and the baseline's derivation is loaded."""
    from verify.core.cache import PURE_CACHE_ENV, code_digest
    from verify.core.faults import _env, apply_fault, copy_tree
    by_id = {f.id: f for f in faults.FAULTS}
    digests = {}
    for name in (None, "main-equation-evader-sign", "synthesis-rotation-start-swap"):
        tree = copy_tree(tmp_path / (name or "baseline"), ROOT)
        if name:
            apply_fault(by_id[name], tree)
        digests[name] = code_digest("derivations.paths", root=tree)
    assert digests["main-equation-evader-sign"] != digests[None] == digests["synthesis-rotation-start-swap"]
    assert _env(tmp_path, tmp_path, tmp_path / "pure")[PURE_CACHE_ENV] == str(tmp_path / "pure")
    assert PURE_CACHE_ENV not in _env(tmp_path, tmp_path)


FAKE_PROBE = '''"""A stand-in probe: the fault (its file's text) says what to do; it counts the probes alive beside it."""
import json, os, sys, time
from pathlib import Path

args = sys.argv[1:]
out = Path(args[args.index("--json") + 1])
live = Path(os.environ["FAKE_LIVE"])
act = (Path(__file__).parent / "act.txt").read_text().strip()
me = live / str(os.getpid())
me.write_text("")
seen = 0
for _ in range(40):   # up to 2 s: long enough to meet the other probe started with it
    seen = max(seen, len(list(live.iterdir())))
    time.sleep(0.05)
(live.parent / f"seen-{os.getpid()}").write_text(str(seen))
me.unlink()
if act == "hang":
    time.sleep(600)
dev = ["x: refuted (expected certified)"] if act == "bad" else []
out.write_text(json.dumps({"deviations": dev, "finished": 1}))
sys.exit(1 if dev else 0)
'''


def test_probes_run_side_by_side_in_the_faults_order_and_a_hang_is_a_timeout(tmp_path, monkeypatch):
    """run_probes keeps `parallel` probes alive at once (each stand-in probe counts the others beside it), gives the
    results in the faults' order whatever order they end in, and ends a probe that outlives its timeout."""
    from verify.core import faults as harness
    root = tmp_path / "root"
    (root / "verify").mkdir(parents=True)
    (root / "verify" / "__init__.py").write_text("")
    (root / "verify" / "fakeprobe.py").write_text(FAKE_PROBE)
    (root / "verify" / "act.txt").write_text("good\n")
    live = tmp_path / "live"
    live.mkdir()
    monkeypatch.setenv("FAKE_LIVE", str(live))
    spec = harness.FaultSpec(module="verify.fakeprobe", faults=(), params=None)
    acts = ["good", "bad", "hang", "good"]
    cat = tuple(harness.Fault(id=f"f{i}", module="m", path="verify/act.txt", old="good\n", new=a + "\n", kind="k",
                             note="n") for i, a in enumerate(acts))
    ended = []
    res = harness.run_probes(cat, lambda f: None, spec, parallel=2, timeout=8.0, root=root,
                            on_result=lambda i, f, r: ended.append(i))
    assert [r["outcome"] for r in res] == ["survived", "detected", "timeout", "survived"]
    assert res[1]["caught_by"] == ["x: refuted (expected certified)"]
    assert sorted(ended) == [0, 1, 2, 3]
    seen = sorted(int(p.read_text()) for p in tmp_path.glob("seen-*"))
    assert len(seen) == 4 and max(seen) == 2   # two at a time, never three
    assert not harness._SCRATCH.trees and not harness._SCRATCH.groups   # every tree removed, every group ended
