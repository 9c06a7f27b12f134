"""Hostile options of ``python -m verify atlas`` (issue 26): each is refused up front with exit 2, a message that names
the option (and the allowed range), no traceback and no ``atlas.json``, in seconds.

Every test but the non-Dask server's runs the command in-process with the engine replaced by one that fails the test:
a refusal must come before a cluster starts or a scheduler is contacted.
"""
from __future__ import annotations

import os
import re

import pytest

from verify.cli import atlas_main
from verify.paper.atlas import AtlasError, AtlasGrid

CHEAP = ["--only", "lemma-7", "--no-cache"]


@pytest.fixture
def no_engine(monkeypatch):
    """An engine that fails the test if the command reaches it."""
    def refuse(*_a, **_k):
        pytest.fail("the engine was started before the options were checked")
    monkeypatch.setattr("verify.cli.DaskEngine.local", refuse)
    monkeypatch.setattr("verify.cli.DaskEngine.connect", refuse)


def _refused(argv, option, capsys, json_path):
    """Run the command; assert exit 2, ``option`` in stderr, no traceback, no atlas.json; return stderr."""
    code = atlas_main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    assert option in err, err
    assert "Traceback" not in err, err
    assert not os.path.isfile(json_path)
    return err


# ----- cells whose game is invalid ---------------------------------------------------------------------------------
@pytest.mark.parametrize("argv", [
    ["--grid", "1x1", "--ve-fraction", "1e-9"],                      # Ve = F rho_v rounds to 0
    ["--grid", "1x1", "--rho-v", "0.1", "0.1", "--ve-fraction", "0.9999999"],   # Ve rounds to Ve_max
    ["--grid", "3x2", "--rho-v", "0.1", "0.9", "--ve-fraction", "0.999999"],   # only the smallest rho_v fails
])
def test_a_cell_with_an_invalid_game_is_a_usage_error_naming_the_options(argv, capsys, tmp_path, no_engine):
    out = tmp_path / "a.json"
    err = _refused(argv + CHEAP + ["--json", str(out)], "--ve-fraction", capsys, out)
    assert "--rho-v" in err and "6 decimals" in err
    # the range the message states is accepted at the same rho_v axis
    lo, hi = (float(x) for x in re.search(r"need ([0-9.e+-]+) <= F <= ([0-9.e+-]+)", err).groups())
    i = argv.index("--rho-v") if "--rho-v" in argv else None
    rho_v = (float(argv[i + 1]), float(argv[i + 2])) if i is not None else (0.1, 0.9)
    n_v = int(argv[argv.index("--grid") + 1].split("x")[0])
    for f in (lo, hi):
        AtlasGrid.regular(n_v, 1, rho_v, (0.5, 0.5), ve_fraction=f)


def test_every_cell_s_game_is_built_with_the_grid():
    g = AtlasGrid.regular(3, 2, (0.2, 0.8), (0.3, 1.0))
    params = g.cell_params()
    assert len(params) == 6 and [p.Ve_max for p in params[::2]] == [0.2, 0.5, 0.8]
    with pytest.raises(AtlasError, match="--ve-fraction"):
        AtlasGrid((0.1, 0.5), (1.0,), ve_fraction=1e-9)
