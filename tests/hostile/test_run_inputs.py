"""Hostile input to ``python -m verify`` (issue 26): parameter files that are not what they seem, a forged or unusable
cache, an interrupted run. Each test reproduces a defect first; each asserts the exit code, the option or field
named in the message, no traceback, and what was written."""
from __future__ import annotations

import hashlib
import json
import os
import threading
import warnings

import pytest

from verify.cli import EXIT_USAGE, main
from verify.core.io import ROOT
from verify.paper.params import GameParameters, ParameterError

CHEAP = "lemma-6"   # a claim whose check runs in milliseconds


def _run(capsys, *argv):
    """``main(argv)`` in-process: ``(exit code, stdout, stderr)``."""
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


# ----- parameter files -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("text, field", [
    ("[game]\nl = 1%s\n" % ("0" * 400), "l"),                 # an int beyond double range: OverflowError in float()
    ("[game]\nq1 = [2.0, -1%s]\n" % ("0" * 400), "q1[1]"),
])
def test_an_integer_beyond_double_range_is_a_parameter_error(tmp_path, capsys, text, field):
    f = tmp_path / "o.toml"
    f.write_text(text)
    code, out, err = _run(capsys, "--params", str(f), "--only", CHEAP, "--no-cache")
    assert code == EXIT_USAGE and "Traceback" not in err
    assert f"{field}: must be finite" in err and "double range" in err
    assert len(err) < 400   # the 401 digits are not echoed back


def test_too_many_digits_and_too_deep_nesting_are_parameter_errors(tmp_path):
    digits = tmp_path / "digits.toml"
    digits.write_text("[game]\nl = 1" + "0" * 5000 + "\n")     # beyond Python's int string limit: a ValueError
    with pytest.raises(ParameterError, match=r"digits.toml: malformed TOML \(Exceeds the limit .*digits\)$"):
        GameParameters.from_toml(digits)
    deep = tmp_path / "deep.toml"
    deep.write_text("[game]\nl = " + "[" * 100_000 + "]" * 100_000 + "\n")   # tomllib recurses: a RecursionError
    with pytest.raises(ParameterError, match="deep.toml: malformed TOML.*nested"):
        GameParameters.from_toml(deep)


def _unblock_after(path, seconds: float = 5.0) -> threading.Timer:
    """Open the FIFO ``path`` for writing after ``seconds``: a reader blocked on it gets end-of-file, so a regression
    fails the test instead of hanging it."""
    def poke():
        try:
            fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK)
            os.close(fd)
        except OSError:
            pass
    t = threading.Timer(seconds, poke)
    t.daemon = True
    t.start()
    return t


@pytest.mark.parametrize("kind", ["fifo", "directory", "device"])
def test_a_parameter_file_must_be_a_regular_file(tmp_path, capsys, kind):
    if kind == "fifo":
        path = tmp_path / "f.toml"
        os.mkfifo(path)
        guard = _unblock_after(path)
    elif kind == "directory":
        path, guard = tmp_path, None
    else:
        path, guard = "/dev/null", None   # an empty read: the defaults, silently
    try:
        code, out, err = _run(capsys, "--params", str(path), "--only", CHEAP, "--no-cache")
    finally:
        if guard:
            guard.cancel()
    assert code == EXIT_USAGE and "Traceback" not in err
    assert str(path) in err and "not a regular file" in err and not out


def test_a_parameter_file_over_one_mib_is_refused(tmp_path):
    big = tmp_path / "big.toml"
    big.write_text("[game]\nl = 1.0\n" + "# padding\n" * 120_000)   # valid TOML, 1.2 MB
    with pytest.raises(ParameterError, match=r"big.toml: .*larger than 1 MiB"):
        GameParameters.from_toml(big)


def test_a_byte_order_mark_is_accepted_and_nul_bytes_are_named(tmp_path):
    bom = tmp_path / "bom.toml"
    bom.write_bytes(b"\xef\xbb\xbf[game]\nl = 2.0\nb = 1.0\nq1 = [3.0, 3.0]\n")   # what some editors write first
    assert GameParameters.from_toml(bom).l == 2.0
    nul = tmp_path / "nul.toml"
    nul.write_bytes(b"[game]\nl = 1.0\x00\n")
    with pytest.raises(ParameterError, match=r"nul.toml: .*NUL byte at offset 14"):
        GameParameters.from_toml(nul)
    utf16 = tmp_path / "utf16.toml"
    utf16.write_bytes("[game]\nl = 1.0\n".encode("utf-16"))   # NUL bytes too, but the encoding is the news
    with pytest.raises(ParameterError, match=r"utf16.toml: not UTF-8 text"):
        GameParameters.from_toml(utf16)


# ----- Ctrl-C --------------------------------------------------------------------------------------------------
def _group(pgid: int) -> list[int]:
    """The live processes of process group ``pgid`` (from /proc)."""
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                stat = open(f"/proc/{d}/stat").read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(stat[2]) == pgid and stat[0] != "Z":
                out.append(int(d))
    return out


@pytest.mark.skipif(not os.path.exists("/proc/self/stat"), reason="needs /proc")
@pytest.mark.parametrize("to", ["the process group", "the main process"])
def test_ctrl_c_ends_the_run_and_its_workers_quietly(tmp_path, to):
    """Ctrl-C printed a KeyboardInterrupt traceback; a SIGINT to the main process alone waited for the busy workers
    to finish their claims (30 s here) first."""
    import signal
    import subprocess
    import sys
    import time
    target = tmp_path / "results.json"
    target.write_text('{"previous": true}')
    # two claims of a few seconds each, on two workers
    proc = subprocess.Popen([sys.executable, "-m", "verify", "--only", "proposition-2", "corollary-1", "--quick",
                             "--no-cache", "--jobs", "2", "--json", str(target), "--figures", str(tmp_path / "fig")],
                            cwd=ROOT, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while len(_group(proc.pid)) < 3 and time.monotonic() < deadline:   # the run and its two workers
            time.sleep(0.05)
        assert len(_group(proc.pid)) >= 3, "the run never started its workers"
        time.sleep(0.3)
        t0 = time.monotonic()
        (os.killpg if to == "the process group" else os.kill)(proc.pid, signal.SIGINT)
        out, err = proc.communicate(timeout=30)
        assert time.monotonic() - t0 < 10
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130 and err.strip().endswith("interrupted") and "Traceback" not in err
    assert target.read_text() == '{"previous": true}'
    deadline = time.monotonic() + 5
    while _group(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not _group(proc.pid), "workers left behind"


def test_ctrl_c_outside_the_run_is_one_line_too(capsys):
    """Before the run starts (parsing, the parameter file) the entry point turns Ctrl-C into the same line and code."""
    from verify.core.io import run_entry_point

    def interrupted_main():
        raise KeyboardInterrupt
    with pytest.raises(SystemExit) as exc:
        run_entry_point(interrupted_main)
    assert exc.value.code == 130 and capsys.readouterr().err == "interrupted\n"


# ----- the cache -----------------------------------------------------------------------------------------------
CHEAP_SET = (CHEAP, "lemma-5", "lemma-10-corrected", "proposition-4")   # four claims of milliseconds each


def test_a_cached_record_edited_by_hand_with_its_sha256_recomputed_is_recomputed(tmp_path, capsys, monkeypatch):
    """The entry digest had no key: whoever edited a record could recompute it, and the run reported the edit."""
    import verify.cli as cli
    monkeypatch.setattr(cli, "DEFAULT_ROOT", tmp_path / "cache")
    argv = ["--only", CHEAP, "--quick", "--json", str(tmp_path / "r.json"), "--figures", str(tmp_path / "fig")]
    assert main(argv) == 0
    (path,) = (tmp_path / "cache" / "claims").glob("*.json")
    blob = json.loads(path.read_text())
    blob["payload"]["methods"][0]["detail"] = "FORGED"
    canonical = json.dumps(blob["payload"], sort_keys=True, default=str).encode()
    (field,) = set(blob) - {"payload"}
    blob[field] = hashlib.sha256(b"claims\0" + path.stem.encode() + b"\0" + canonical).hexdigest()   # the old digest
    path.write_text(json.dumps(blob))
    capsys.readouterr()
    assert main(argv) == 0
    rec = json.loads((tmp_path / "r.json").read_text())["claims"][CHEAP]
    assert rec["cached"] is False and "FORGED" not in json.dumps(rec)
    assert main(argv) == 0 and json.loads((tmp_path / "r.json").read_text())["claims"][CHEAP]["cached"] is True


@pytest.mark.parametrize("how", ["root under a file", "claims is a file", "records are directories"])
def test_an_unusable_cache_is_one_warning_and_the_run_completes(tmp_path, capsys, monkeypatch, how):
    """A cache that cannot be read or written (a file where a directory should be: meaningful as root too) warned
    once per claim; the run must complete, write its results and warn once."""
    import verify.cli as cli
    root = tmp_path / "cache"
    argv = ["--only", *CHEAP_SET, "--quick", "--jobs", "1", "--json", str(tmp_path / "r.json"),
            "--figures", str(tmp_path / "fig")]
    if how == "root under a file":
        (tmp_path / "file").write_text("x")
        root = tmp_path / "file" / "cache"
    elif how == "claims is a file":
        root.mkdir()
        (root / "claims").write_text("x")
    monkeypatch.setattr(cli, "DEFAULT_ROOT", root)
    if how == "records are directories":
        assert main(argv) == 0
        for path in (root / "claims").glob("*.json"):
            path.unlink()
            path.mkdir()
    (tmp_path / "r.json").unlink(missing_ok=True)
    capsys.readouterr()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code, out, err = _run(capsys, *argv)
    assert code == 0 and "Traceback" not in err
    assert len([w for w in caught if "cache" in str(w.message)]) == 1, [str(w.message) for w in caught]
    data = json.loads((tmp_path / "r.json").read_text())
    assert sorted(data["claims"]) == sorted(CHEAP_SET) and not any(r["cached"] for r in data["claims"].values())
