"""The command line: exit codes, clear errors for bad input, --only, --list."""
import json
import os
import shutil
import stat
import subprocess
import sys

import pytest

from verify.cli import EXIT_INTERRUPTED, EXIT_OK, EXIT_REPORT, EXIT_USAGE, EXIT_WRITE, _json_lock, main


def test_list_names_every_claim(capsys, catalogue_ids):
    assert main(["--list"]) == EXIT_OK
    out = capsys.readouterr().out
    assert "lemma-10" in out and "theorem-3" in out
    from verify.core import REGISTRY
    listed = [line.split()[0] for line in out.splitlines()]
    assert listed == REGISTRY.ids() and sorted(listed) == sorted(catalogue_ids)   # every id, in catalogue order


def test_only_one_claim(capsys, tmp_path):
    code = main(["--only", "lemma-11", "--no-cache", "--json", str(tmp_path / "r.json"), "--figures", str(tmp_path)])
    assert code == EXIT_OK
    data = json.loads((tmp_path / "r.json").read_text())
    assert list(data["claims"]) == ["lemma-11"] and data["claims"]["lemma-11"]["status"] == "certified"
    assert not (tmp_path / "proof-check.pdf").exists()  # --only never builds the report


def test_unknown_claim_is_a_usage_error(capsys):
    assert main(["--only", "lemma-99"]) == EXIT_USAGE
    assert "unknown claim id 'lemma-99'" in capsys.readouterr().err


@pytest.mark.parametrize("text, needle", [
    ("[game]\nVe_max = 1.5\n", "Ve_max < Vp_max"),
    ("[game]\nb = 3.0\n", "b <= l"),
    ("[game]\nl = -1.0\n", "l: capture distance must be > 0"),
    ("[game\n", "malformed TOML"),
])
def test_bad_parameter_file_is_a_clear_usage_error(tmp_path, text, needle):
    f = tmp_path / "robot.toml"
    f.write_text(text)
    proc = subprocess.run([sys.executable, "-m", "verify", "--params", str(f), "--only", "eq-1"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == EXIT_USAGE
    assert needle in proc.stderr and "Traceback" not in proc.stderr


def test_bad_jobs(capsys):
    assert main(["--jobs", "0", "--only", "eq-1"]) == EXIT_USAGE


def test_quick_and_thorough_are_exclusive(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--quick", "--thorough", "--only", "eq-1"])
    assert exc.value.code == EXIT_USAGE
    assert "not allowed with argument" in capsys.readouterr().err


def test_thorough_is_documented_and_parsed(capsys):
    from verify.cli import build_parser
    assert build_parser().parse_args(["--thorough"]).thorough is True
    assert build_parser().parse_args([]).thorough is False
    with pytest.raises(SystemExit):
        main(["--help"])
    assert "--thorough" in capsys.readouterr().out


# ----- hostile output paths (issue 26) ---------------------------------------------------------------------------
CHEAP = "lemma-6"   # a claim whose check runs in milliseconds


def _run(capsys, *argv):
    """``main(argv)`` in-process: ``(exit code, stdout, stderr)``."""
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_ending_in_a_slash_is_a_directory_not_a_file(tmp_path, capsys):
    """``--json out/run/`` wrote a file named ``run``."""
    code, out, err = _run(capsys, "--only", CHEAP, "--no-cache", "--json", f"{tmp_path / 'run'}/",
                          "--figures", str(tmp_path / "fig"))
    assert code == EXIT_USAGE and "--json" in err and "directory" in err and "Traceback" not in err
    assert not (tmp_path / "run").exists() and not out


@pytest.mark.parametrize("kind", ["directory", "fifo", "lock is a directory"])
def test_json_naming_a_directory_or_a_special_file_is_refused(tmp_path, capsys, kind):
    """A FIFO (or, as root, ``/dev/null``) passed the writability check and was replaced by a regular file."""
    target = tmp_path / "results.json"
    if kind == "lock is a directory":
        (tmp_path / "results.json.lock").mkdir()
    else:
        target.mkdir() if kind == "directory" else os.mkfifo(target)
    code, out, err = _run(capsys, "--only", CHEAP, "--no-cache", "--json", str(target), "--figures", str(tmp_path / "fig"))
    assert code == EXIT_USAGE and "--json" in err and "Traceback" not in err
    assert {"directory": "is a directory", "fifo": "not a regular file", "lock is a directory": "cannot take the lock"}[kind] in err
    if kind == "directory":
        assert target.is_dir() and not any(target.iterdir())
    elif kind == "fifo":
        assert stat.S_ISFIFO(target.stat().st_mode)
    else:
        assert not target.exists()


def test_json_through_a_symlink_locks_and_writes_its_target(tmp_path, capsys):
    """A symlink to another run's results.json got past that run's lock and was replaced by a file: the link is
    followed, and the lock taken is the target's (the file actually written)."""
    other = tmp_path / "other" / "results.json"
    other.parent.mkdir()
    other.write_text("{}")
    link = tmp_path / "link.json"
    link.symlink_to(other)
    held = _json_lock(other)   # the other run, still writing
    try:
        argv = ["--only", CHEAP, "--no-cache", "--json", str(link), "--figures", str(tmp_path / "fig")]
        code, out, err = _run(capsys, *argv)
        assert code == EXIT_USAGE and "--json" in err and "another run" in err
        assert link.is_symlink() and other.read_text() == "{}"
    finally:
        held.close()
    code, out, err = _run(capsys, *argv)
    assert code == EXIT_OK, err
    assert link.is_symlink() and list(json.loads(other.read_text())["claims"]) == [CHEAP]


@pytest.mark.parametrize("kind", ["a regular file", "under a regular file"])
def test_figures_must_be_a_writable_directory_before_any_work(tmp_path, capsys, kind):
    """``--figures`` naming a file gave every claim an ``error`` record, the reason only in the JSON."""
    blocker = tmp_path / "figures"
    blocker.write_text("not a directory")
    figures = blocker if kind == "a regular file" else blocker / "sub"
    code, out, err = _run(capsys, "--only", CHEAP, "--no-cache", "--json", str(tmp_path / "r.json"), "--figures", str(figures))
    assert code == EXIT_USAGE and "--figures" in err and "Traceback" not in err
    assert not (tmp_path / "r.json").exists() and not out


def test_the_same_id_twice_runs_once(tmp_path, capsys):
    code, out, err = _run(capsys, "--only", CHEAP, CHEAP, "--no-cache", "--json", str(tmp_path / "r.json"),
                          "--figures", str(tmp_path / "fig"))
    assert code == EXIT_OK and out.count(f"] {CHEAP}") == 1
    assert json.loads((tmp_path / "r.json").read_text())["run"]["only"] == [CHEAP]


@pytest.mark.parametrize("option", ["--json", "--figures", "--params"])
def test_an_empty_path_is_refused(tmp_path, capsys, option, monkeypatch):
    """``--figures ""`` wrote the figures into the current directory (``Path("")`` is ``.``), ``--json ""`` was
    ignored."""
    monkeypatch.chdir(tmp_path)
    argv = {"--json": str(tmp_path / "r.json"), "--figures": str(tmp_path / "fig"), option: ""}
    code, out, err = _run(capsys, "--only", CHEAP, "--no-cache", *[x for kv in argv.items() for x in kv])
    assert code == EXIT_USAGE and option in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_results_that_cannot_be_written_are_reported_after_the_table(tmp_path, capsys, monkeypatch):
    """The reports directory became unwritable during the run: a traceback, no table, no results.json."""
    import verify.cli as cli
    reports = tmp_path / "reports"
    target = reports / "results.json"
    real = cli.run_claims

    def run_then_lose_the_directory(cfg, *args, **kwargs):
        doc = real(cfg, *args, **kwargs)
        shutil.rmtree(reports)
        reports.write_text("a file where the directory was")   # unwritable for root too
        return doc
    monkeypatch.setattr(cli, "run_claims", run_then_lose_the_directory)
    code, out, err = _run(capsys, "--only", CHEAP, "--no-cache", "--json", str(target), "--figures", str(tmp_path / "fig"))
    assert code == EXIT_WRITE and "Traceback" not in err
    lines = [line for line in err.splitlines() if str(target) in line]
    assert len(lines) == 1 and "--json" in lines[0] and f"(File exists: {reports})" in lines[0]
    assert f"] {CHEAP}" in out and "results:" not in out   # the table, and no claim that the file was written


def test_an_interrupted_run_exits_130_and_keeps_the_previous_results(tmp_path, capsys, monkeypatch):
    import verify.cli as cli
    target = tmp_path / "results.json"
    target.write_text('{"previous": true}')

    def interrupted(cfg, *args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(cli, "run_claims", interrupted)
    code, out, err = _run(capsys, "--only", CHEAP, "--no-cache", "--json", str(target), "--figures", str(tmp_path / "fig"))
    assert code == EXIT_INTERRUPTED == 130 and err == "interrupted\n" and not out
    assert target.read_text() == '{"previous": true}'
    held = _json_lock(target)   # and the lock was released
    assert held
    held.close()


@pytest.mark.parametrize("umask", [0o022, 0o077])
def test_results_json_has_the_usual_mode(tmp_path, capsys, umask):
    """results.json was 0600 whatever the umask (mkstemp's mode)."""
    old = os.umask(umask)
    try:
        code, out, err = _run(capsys, "--only", CHEAP, "--no-cache", "--json", str(tmp_path / "r.json"),
                              "--figures", str(tmp_path / "fig"))
    finally:
        os.umask(old)
    assert code == EXIT_OK and stat.S_IMODE((tmp_path / "r.json").stat().st_mode) == 0o666 & ~umask


def test_a_report_that_cannot_be_written_is_one_line_and_exit_4(tmp_path, capsys, monkeypatch):
    """A full run whose .tex cannot be written (a directory in its place) ended in a traceback after the table."""
    import dataclasses

    import verify.cli as cli
    real = cli.run_claims
    monkeypatch.setattr(cli, "run_claims", lambda cfg, *a, **k: real(dataclasses.replace(cfg, ids=(CHEAP,)), *a, **k))
    (tmp_path / "proof-check.tex").mkdir()
    code, out, err = _run(capsys, "--quick", "--no-pdf", "--no-cache", "--json", str(tmp_path / "results.json"),
                          "--figures", str(tmp_path / "fig"))
    assert code == EXIT_REPORT and "Traceback" not in err
    assert f"cannot write the report {tmp_path / 'proof-check.tex'}" in err and f"] {CHEAP}" in out
    assert json.loads((tmp_path / "results.json").read_text())["claims"][CHEAP]["status"] == "certified"
