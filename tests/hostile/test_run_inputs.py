"""Hostile input to ``python -m verify`` (issue 26): parameter files that are not what they seem, a forged or unusable
cache, an interrupted run. Each test reproduces a defect first; each asserts the exit code, the option or field
named in the message, no traceback, and what was written."""
from __future__ import annotations


import pytest

from verify.cli import EXIT_USAGE, main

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
