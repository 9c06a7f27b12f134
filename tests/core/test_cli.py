"""The command line: exit codes, clear errors for bad input, --only, --list."""
import json
import subprocess
import sys

import pytest

from verify.cli import EXIT_OK, EXIT_USAGE, main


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
