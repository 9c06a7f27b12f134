"""Hostile options of ``python -m verify atlas`` (issue 26): each is refused up front with exit 2, a message that names
the option (and the allowed range), no traceback and no ``atlas.json``, in seconds.

Every test but the non-Dask server's runs the command in-process with the engine replaced by one that fails the test:
a refusal must come before a cluster starts or a scheduler is contacted.
"""
from __future__ import annotations

import math
import os
import re
import socket
import threading
import time

import pytest

from verify.cli import atlas_main
from verify.core import REGISTRY
from verify.paper import atlas as atlas_mod
from verify.paper.atlas import MAX_CELLS, AtlasError, AtlasGrid, atlas_claims, cost_estimate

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


# ----- a server that is not a Dask scheduler ------------------------------------------------------------------------
@pytest.fixture
def banner_server():
    """A TCP server on a free local port that greets each client with ``banner`` and then waits (as sshd does)."""
    servers = []

    def start(banner: bytes) -> str:
        srv = socket.socket()
        srv.bind(("127.0.0.1", 0))
        srv.listen()
        conns = []

        def serve():
            while True:
                try:
                    conn, _ = srv.accept()
                except OSError:
                    return
                conns.append(conn)
                if banner:
                    conn.sendall(banner)
        threading.Thread(target=serve, daemon=True).start()
        servers.append((srv, conns))
        return f"tcp://127.0.0.1:{srv.getsockname()[1]}"
    yield start
    for srv, conns in servers:
        srv.close()
        for c in conns:
            c.close()


@pytest.mark.parametrize("banner", [b"SSH-2.0-OpenSSH\r\n", b"HTTP/1.1 400 Bad Request\r\n\r\n",
                                    (16).to_bytes(8, "little") + b"\xff" * 16, b""],
                         ids=["ssh", "http", "short-frame-of-junk", "silent"])
def test_a_server_that_is_not_a_dask_scheduler_is_a_usage_error(banner, banner_server, capsys, tmp_path, monkeypatch):
    monkeypatch.setattr("verify.cli.DaskEngine.local", lambda *a, **k: pytest.fail("ran locally instead"))
    address = banner_server(banner)
    out = tmp_path / "a.json"
    t0 = time.perf_counter()
    err = _refused(["--scheduler", address, "--connect-timeout", "1", "--grid", "1x1"] + CHEAP + ["--json", str(out)],
                   "--scheduler", capsys, out)
    took = time.perf_counter() - t0
    assert address in err and ("not a Dask scheduler" in err or "within 1 s" in err), err
    assert took < 15, f"took {took:.1f} s"


# ----- addresses that are not addresses -----------------------------------------------------------------------------
@pytest.mark.parametrize("address", ["", "   ", "not an address", "tcp://127.0.0.1", "tcp://127.0.0.1:99999",
                                     "tcp://127.0.0.1:0", "tcp://:8786", "http://127.0.0.1:8786", "inproc://x",
                                     "tcp://127.0.0.1:8786/path", "tcp://bad host:8786", "TCP://127.0.0.1:8786"])
def test_an_empty_or_malformed_scheduler_address_is_refused(address, capsys, tmp_path, no_engine):
    out = tmp_path / "a.json"
    err = _refused(["--scheduler", address, "--grid", "1x1"] + CHEAP + ["--json", str(out)], "--scheduler", capsys, out)
    assert "tcp://HOST:PORT" in err, err


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:8786", "tls://scheduler.example.org:8786", "127.0.0.1:8786",
                                     "tcp://[::1]:8786", "ws://node-3:8786", "tcp://Node_1.local:1"])
def test_well_formed_scheduler_addresses_pass_the_check(address):
    from verify.core.engine import check_address
    assert check_address(address) == address.strip()


# ----- grids too large to run ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("grid", ["1000x1000", "21x20", "1x401"])
def test_a_grid_beyond_the_limit_is_refused_with_an_estimate(grid, capsys, tmp_path, no_engine):
    out = tmp_path / "a.json"
    t0 = time.perf_counter()
    err = _refused(["--grid", grid, "--json", str(out)], "--grid", capsys, out)
    assert time.perf_counter() - t0 < 5
    nv, nd = (int(t) for t in grid.split("x"))
    assert f"limit of {MAX_CELLS} cells" in err and f"{nv * nd} cells" in err
    # the estimate is the registry's declared cost of the default claims, cells x sum of Claim.cost
    per_cell = sum(REGISTRY[c].cost for c in atlas_claims())
    assert cost_estimate(nv * nd, atlas_claims()) == nv * nd * per_cell
    assert f"{per_cell:g} s a cell" in err and atlas_mod.format_duration(nv * nd * per_cell) in err


def test_the_limit_itself_is_accepted_and_the_estimate_follows_the_claims():
    assert AtlasGrid.regular(20, 20).shape == (20, 20) and MAX_CELLS == 400
    with pytest.raises(AtlasError, match="--grid"):
        AtlasGrid.regular(20, 21)
    assert cost_estimate(10, ["lemma-7", "theorem-5-corrected"]) == 10 * (REGISTRY["lemma-7"].cost
                                                                        + REGISTRY["theorem-5-corrected"].cost)
    assert atlas_mod.format_duration(59) == "59 s" and atlas_mod.format_duration(3 * 3600) == "3.0 h"


# ----- where the output goes ----------------------------------------------------------------------------------------
def test_figures_that_is_a_file_is_refused_up_front(capsys, tmp_path, no_engine):
    (tmp_path / "afile").write_text("")
    out = tmp_path / "a.json"
    for figs in (tmp_path / "afile", tmp_path / "afile" / "sub"):
        err = _refused(["--grid", "1x1", "--figures", str(figs)] + CHEAP + ["--json", str(out)], "--figures", capsys, out)
        assert str(figs) in err and "directory" in err


@pytest.mark.parametrize("where", ["chmod", "proc"])
def test_figures_in_a_read_only_place_is_refused_up_front(where, capsys, tmp_path, no_engine):
    if where == "chmod":
        figs = tmp_path / "ro"
        figs.mkdir()
        figs.chmod(0o555)
        if os.access(figs, os.W_OK):
            pytest.skip("the permission bits do not bind this user (root); the 'proc' case covers it")
    else:
        if not os.path.isdir("/proc/self"):
            pytest.skip("no /proc")
        figs = "/proc/atlas-figures"   # not creatable, for root too
    out = tmp_path / "a.json"
    try:
        _refused(["--grid", "1x1", "--figures", str(figs)] + CHEAP + ["--json", str(out)], "--figures", capsys, out)
    finally:
        if where == "chmod":
            figs.chmod(0o755)


def test_an_empty_figures_path_is_refused(capsys, tmp_path, no_engine):
    out = tmp_path / "a.json"
    _refused(["--grid", "1x1", "--figures", ""] + CHEAP + ["--json", str(out)], "--figures", capsys, out)


@pytest.mark.parametrize("kind", ["directory", "trailing-slash", "empty", "under-a-file"])
def test_json_that_is_not_a_file_path_is_refused(kind, capsys, tmp_path, no_engine):
    (tmp_path / "jdir").mkdir()
    (tmp_path / "afile").write_text("")
    path = {"directory": str(tmp_path / "jdir"), "trailing-slash": str(tmp_path / "new") + "/", "empty": "",
            "under-a-file": str(tmp_path / "afile" / "a.json")}[kind]
    _refused(["--grid", "1x1"] + CHEAP + ["--json", path], "--json", capsys, path or "atlas.json")
    assert not (tmp_path / "new").exists() and (tmp_path / "afile").read_text() == ""


@pytest.mark.parametrize("figs", ["same", "under"])
def test_figures_at_or_under_the_json_file_is_refused(figs, capsys, tmp_path, no_engine):
    out = tmp_path / "a.json"
    where = out if figs == "same" else out / "figs"
    _refused(["--grid", "1x1"] + CHEAP + ["--json", str(out), "--figures", str(where)], "--figures", capsys, out)


# ----- ranges that collapse under the rounding ---------------------------------------------------------------------
@pytest.mark.parametrize("argv, option, collapsed", [
    (["--grid", "2x1", "--rho-v", "0.12341", "0.12344"], "--rho-v", "0.1234"),
    (["--grid", "1x3", "--rho-d", "0.5", "0.50001"], "--rho-d", "0.5"),
    (["--grid", "1x1", "--rho-v", "0.00001", "0.00001"], "--rho-v", "0.0"),
    (["--grid", "2x1", "--rho-v", "0.5", "0.99999"], "--rho-v", "1.0"),
])
def test_a_range_that_collapses_under_the_rounding_says_so(argv, option, collapsed, capsys, tmp_path, no_engine):
    out = tmp_path / "a.json"
    err = _refused(argv + CHEAP + ["--json", str(out)], option, capsys, out)
    assert "rounded to 4 decimals" in err and collapsed in err, err


def test_the_cost_estimate_is_finite_for_every_selection():
    for ids in (atlas_claims(), [c.id for c in REGISTRY if c.general]):
        assert math.isfinite(cost_estimate(MAX_CELLS, ids)) and cost_estimate(1, ids) > 0
