"""Hostile input to ``python -m verify.paper.faults`` (issue 26): every option is checked before any work.

A bad option is a usage error (exit 2) whose one-line message names the option and what it allows, with no traceback
and nothing written. A SIGTERM or a Ctrl-C ends the probe (it runs in its own session, so no signal reaches it by
itself) and removes the temporary trees, then exits with 128 + the signal.

The options are checked by calling the command line's ``main`` in-process with the harness's work replaced by a
stand-in that records what it was asked to run (a real fault run takes seconds; a wrong ``--sample`` an hour); only the
signal test starts the real harness, and stops it as soon as its probe exists.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from verify.core import faults as harness
from verify.core.io import ROOT
from verify.core.procs import max_workers
from verify.paper import faults

N = len(faults.FAULTS)
DEFAULT_REPORT = ROOT / "reports" / "faults.json"


def _state(path: Path):
    """What is at ``path`` (``None`` when nothing): a report the test must not write or replace."""
    return (path.stat().st_mtime_ns, path.stat().st_size) if path.exists() else None


@pytest.fixture
def work(monkeypatch):
    """The harness's work (:func:`verify.core.faults.run_faults`) replaced by a stand-in: the list of its calls (the
    faults and options it was given), empty when the command line refused before starting."""
    calls: list[dict] = []
    before = _state(DEFAULT_REPORT)

    def stand_in(selected, spec, **kw):
        calls.append({"ids": [f.id for f in selected], **kw})
        return {"valid": True, "detected": 0, "total": len(selected), "rate": 0.0, "seconds": 0.0, "by_module": {},
                "by_batch": {}, "survivors": []}

    monkeypatch.setattr(harness, "run_faults", stand_in)
    yield calls
    assert _state(DEFAULT_REPORT) == before, f"{DEFAULT_REPORT} was written"


def _run(argv: list[str], capsys) -> tuple[int, str, str]:
    """``python -m verify.paper.faults ARGV`` in-process: (exit code, stdout, stderr); argparse's own refusals too."""
    try:
        code = faults.main(argv)
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 1
    except KeyboardInterrupt:   # escaped the command line: a failure here, not pytest's own Ctrl-C
        code = -signal.SIGINT
    out, err = capsys.readouterr()
    return code, out, err


def _refused(argv, capsys, work, option: str, *words: str) -> str:
    """Assert ``argv`` is a usage error naming ``option`` (and ``words``), before any work; returns stderr."""
    code, out, err = _run(argv, capsys)
    assert code == 2, (code, out, err)
    assert option in err and all(w in err for w in words), err
    assert "Traceback" not in err and not work, (err, work)
    return err


@pytest.mark.parametrize("k", [0, -3, N + 1])
def test_a_sample_outside_one_to_the_catalogue_size_is_refused(k, tmp_path, capsys, work):
    # 0 ran the whole catalogue (about an hour) and -3 ran 52 faults
    _refused(["--sample", str(k), "--json", str(tmp_path / "f.json")], capsys, work, "--sample", f"1 <= K <= {N}",
             f"got {k}")
    assert not list(tmp_path.iterdir())


def test_a_sample_is_bounded_by_the_faults_given_to_only(tmp_path, capsys, work):
    two = [f.id for f in faults.FAULTS[:2]]
    _refused(["--only", *two, "--sample", "3", "--json", str(tmp_path / "f.json")], capsys, work, "--sample",
             "1 <= K <= 2")


def test_a_sample_is_spread_over_the_whole_catalogue(tmp_path, capsys, work):
    # with K > N/2 the old stride (N // K = 1) took the first K faults: the last modules were never sampled
    k = N // 2 + 3
    code, _, err = _run(["--sample", str(k), "--json", str(tmp_path / "f.json")], capsys)
    assert code == 0, err
    ids = work[0]["ids"]
    assert len(ids) == len(set(ids)) == k
    assert faults.FAULTS[-1].id in ids or faults.FAULTS[-2].id in ids


@pytest.mark.parametrize("where", ["a directory", "a path ending in /", "a missing directory"])
def test_a_json_path_that_cannot_take_the_report_is_refused_before_the_run(where, tmp_path, capsys, work):
    # the report was lost at the end, with a traceback (a directory) or written somewhere else (a trailing /)
    target = {"a directory": str(tmp_path), "a path ending in /": f"{tmp_path}/report/",
              "a missing directory": str(tmp_path / "no" / "such" / "faults.json")}[where]
    _refused(["--only", faults.FAULTS[0].id, "--json", target], capsys, work, "--json")
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("ids", [["no-such-fault"], [""], [faults.FAULTS[0].id, "no-such-fault"]],
                         ids=["unknown", "empty", "one-of-two"])
def test_an_unknown_fault_id_is_a_usage_error(ids, tmp_path, capsys, work):
    err = _refused(["--only", *ids, "--json", str(tmp_path / "f.json")], capsys, work, "--only", "unknown fault id")
    assert repr("no-such-fault" if ids != [""] else "") in err


def test_a_fault_given_twice_is_refused(tmp_path, capsys, work):
    # it ran twice and counted twice in the detection rate
    fid = faults.FAULTS[0].id
    _refused(["--only", fid, fid, "--json", str(tmp_path / "f.json")], capsys, work, "--only", "twice", fid)


@pytest.mark.parametrize("option", ["--only", "--claims"])
def test_an_empty_list_is_refused(option, capsys, work):
    _refused([option], capsys, work, option)


@pytest.mark.parametrize("n", [0, -1, max_workers() + 1])
def test_jobs_outside_one_to_the_workers_bound_is_refused(n, tmp_path, capsys, work):
    _refused(["--jobs", str(n), "--json", str(tmp_path / "f.json")], capsys, work, "--jobs",
             f"1 <= N <= {max_workers()}", f"got {n}")


def test_an_unknown_claim_id_is_refused_before_the_baseline(tmp_path, capsys, work):
    # it reached the baseline, whose probe crashed: "the unmodified tree deviates" (exit 3) after seconds of work
    _refused(["--only", faults.FAULTS[0].id, "--claims", "lemma-6", "no-such-claim", "--json", str(tmp_path / "f.json")],
             capsys, work, "--claims", "'no-such-claim'")


def test_the_probe_needs_its_paths(capsys, work):
    _refused(["--probe"], capsys, work, "--probe", "--json", "--figures")


def test_valid_options_reach_the_run(tmp_path, capsys, work):
    """The stand-in is reached when the options are good (so the refusals above are the checks', not its)."""
    out = tmp_path / "f.json"
    code, stdout, err = _run(["--only", faults.FAULTS[0].id, "--claims", "lemma-6", "--jobs", "1", "--json", str(out)],
                             capsys)
    assert code == 0 and out.is_file(), err
    assert work == [{"ids": [faults.FAULTS[0].id], "jobs": 1, "full": False, "progress": False,
                     "only_claims": ["lemma-6"], "select": True}]
    work.clear()
    assert _run(["--only", faults.FAULTS[0].id, "--all-claims", "--json", str(out)], capsys)[0] == 0
    assert work[0]["select"] is False and work[0]["only_claims"] is None


def test_against_must_be_a_faults_json(tmp_path, capsys, work):
    bad = tmp_path / "other.json"
    bad.write_text('{"kind": "claim-atlas"}')
    _refused(["--only", faults.FAULTS[0].id, "--against", str(bad), "--json", str(tmp_path / "f.json")], capsys, work,
             "--against")
    _refused(["--only", faults.FAULTS[0].id, "--against", str(tmp_path / "none.json"), "--json",
              str(tmp_path / "f.json")], capsys, work, "--against")


def test_ctrl_c_prints_one_line_and_writes_nothing(tmp_path, capsys, monkeypatch):
    def interrupted(*a, **kw):
        raise KeyboardInterrupt
    monkeypatch.setattr(harness, "run_faults", interrupted)
    code, out, err = _run(["--only", faults.FAULTS[0].id, "--json", str(tmp_path / "f.json")], capsys)
    assert code == 128 + signal.SIGINT, err
    assert len(err.strip().splitlines()) == 1 and "SIGINT" in err and "Traceback" not in err, err
    assert not list(tmp_path.iterdir())


# ----- a signal to the real harness -------------------------------------------------------------------------------
def _procs() -> dict[int, tuple[int, int, str, str]]:
    """Every process: pid -> (parent pid, process group, state, command line); zombies are dead."""
    found = {}
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
            cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:   # it ended while we looked
            continue
        found[int(d.name)] = (int(fields[1]), int(fields[2]), fields[0], cmd)
    return found


def _alive_in_group(pgid: int) -> list[int]:
    return [pid for pid, (_, g, state, _) in _procs().items() if (g == pgid or pid == pgid) and state != "Z"]


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process table from /proc")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=lambda s: s.name)
def test_a_signal_ends_the_probe_and_removes_the_temporary_trees(sig, tmp_path):
    # the probe (its own session) was left running under pid 1 and the verify-fault-* trees stayed in the temp dir
    scratch = tmp_path / "tmp"   # the harness's private temp dir: what is left in it is exactly what it left
    scratch.mkdir()
    out = tmp_path / "faults.json"
    env = {**os.environ, "TMPDIR": str(scratch)}
    # a slow claim (partition-ocp, seconds even at --quick): a harness that waited for its probe instead of ending it
    # would exit late, and still leave nothing behind
    proc = subprocess.Popen([sys.executable, "-m", "verify.paper.faults", "--only", faults.FAULTS[0].id, "--claims",
                             "partition-ocp", "--jobs", "1", "--json", str(out)], cwd=ROOT, env=env, text=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            # a Ctrl-C reaches it even where this test runs with SIGINT ignored (a background job)
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    probe = None
    try:
        deadline = time.monotonic() + 30
        while probe is None and time.monotonic() < deadline and proc.poll() is None:
            probe = next((pid for pid, (ppid, _, _, cmd) in _procs().items() if ppid == proc.pid and "--probe" in cmd),
                         None)
            time.sleep(0.05)
        assert probe is not None, "the harness started no probe"
        assert list(scratch.glob("verify-fault-*"))
        proc.send_signal(sig)
        sent = time.monotonic()
        _, err = proc.communicate(timeout=10)
        assert time.monotonic() - sent < 3, "the harness waited for its probe instead of ending it"
        assert proc.returncode == 128 + sig, err
        assert "Traceback" not in err and sig.name in err and len(err.strip().splitlines()) == 1, err
        deadline = time.monotonic() + 5
        while _alive_in_group(probe) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not _alive_in_group(probe), "the probe or its workers outlived the harness"
        assert not list(scratch.iterdir()) and not out.exists()
    finally:
        proc.kill()
        proc.wait()
        if probe is not None and _alive_in_group(probe):   # a failing run's orphans
            os.killpg(probe, signal.SIGKILL)
