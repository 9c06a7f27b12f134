"""The one cache (``verify.core.cache``): keys follow the code that computes an entry, and nothing untrusted is read."""
from __future__ import annotations

import hashlib
import json
import os
import stat
import warnings

import pytest

from verify.core.cache import SECRET, Cache, code_digest, module_closure
from verify.core.io import ROOT


def _tree(tmp_path):
    """A toy repository: ``verify/a.py`` imports ``verify/b.py`` inside a function; ``verify/c.py`` is unrelated."""
    pkg = tmp_path / "verify"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("def f():\n    from verify.b import g\n    return g()\n")
    (pkg / "b.py").write_text("def g():\n    return 1\n")
    (pkg / "c.py").write_text("X = 1\n")
    (tmp_path / "derivations").mkdir()
    return pkg


def test_the_closure_follows_function_level_imports_and_parents(tmp_path):
    pkg = _tree(tmp_path)
    assert module_closure(["verify.a"], tmp_path) == sorted([pkg / "__init__.py", pkg / "a.py", pkg / "b.py"])


def test_a_key_changes_with_the_code_on_its_path_only(tmp_path):
    pkg = _tree(tmp_path)
    before = code_digest("verify.a", root=tmp_path)
    (pkg / "c.py").write_text("X = 2\n")                 # not on a's path
    assert code_digest("verify.a", root=tmp_path) == before
    (pkg / "b.py").write_text("def g():\n    return 2\n")  # imported by a, inside a function
    os.utime(pkg / "b.py", ns=(1, 1))                     # (same size: the memo sees the new modification time)
    assert code_digest("verify.a", root=tmp_path) != before


def test_the_claim_modules_closure_holds_the_core_and_the_derivations():
    files = {p.relative_to(ROOT).as_posix() for p in module_closure(["verify.paper.claims.model"])}
    assert {"verify/paper/claims/model.py", "verify/paper/claims/catalogue.py", "verify/core/registry.py",
            "derivations/model.py"} <= files
    assert "verify/paper/claims/section5.py" not in files   # another claim's module is not on its path


def test_entries_round_trip_and_keys_differ_by_data_and_namespace(tmp_path):
    c = Cache(tmp_path)
    k1, k2 = c.key("n", {"a": 1}), c.key("n", {"a": 2})
    assert k1 != k2 and c.key("m", {"a": 1}) != k1 and c.key("n", {"a": 1}) == k1
    assert c.get_json("n", k1) is None
    assert c.put_json("n", k1, {"x": [1.5, float("inf")], 3: "three"}) == {"x": [1.5, float("inf")], "3": "three"}
    assert c.get_json("n", k1) == {"x": [1.5, float("inf")], "3": "three"}
    assert c.get_json("n", k1, valid=lambda p: "y" in p) is None   # the caller's validation


@pytest.mark.parametrize("tamper", ["edit", "move", "truncate"])
def test_a_tampered_entry_is_not_trusted(tmp_path, tamper):
    c = Cache(tmp_path)
    k, other = c.key("n", {"a": 1}), c.key("n", {"a": 2})
    c.put_json("n", k, {"value": 1})
    path = tmp_path / "n" / f"{k}.json"
    blob = json.loads(path.read_text())
    if tamper == "edit":      # the payload changed, the digest kept
        blob["payload"]["value"] = 2
        path.write_text(json.dumps(blob))
    elif tamper == "move":    # a valid entry under another key: the digest binds the key
        (tmp_path / "n" / f"{other}.json").write_text(path.read_text())
        path.unlink()
        k = other
    else:
        path.write_text(path.read_text()[:20])
    assert c.get_json("n", k) is None


def test_binary_entries_and_an_unwritable_cache(tmp_path):
    c = Cache(tmp_path)
    c.put_npz("h", "k", x=[1.0, 2.0])
    assert list(c.get_npz("h", "k")["x"]) == [1.0, 2.0]
    (tmp_path / "h" / "k.npz").write_bytes(b"not an archive")
    assert c.get_npz("h", "k") is None
    blocked = tmp_path / "file"
    blocked.write_text("a file where the cache's root should be")
    bad = Cache(blocked)
    with pytest.warns(RuntimeWarning, match="not usable"):
        bad.put_json("n", "k", {"a": 1})
    assert bad.get_json("n", "k") is None
    with bad.lock("n", ["k"]):
        pass
    assert Cache(None).get_json("n", "k") is None and not Cache(None).enabled


def test_entries_have_the_usual_mode(tmp_path):
    """Cache entries were 0600 whatever the umask (mkstemp's mode)."""
    old = os.umask(0o022)
    try:
        c = Cache(tmp_path)
        c.put_json("n", "k", {"a": 1})
        c.put_npz("h", "k", x=[1.0])
    finally:
        os.umask(old)
    for path in [tmp_path / "n" / "k.json", tmp_path / "h" / "k.npz"]:
        assert stat.S_IMODE(path.stat().st_mode) == 0o644, path
    assert not list(tmp_path.rglob("*.tmp"))


# ----- the keyed digest (issue 26) ------------------------------------------------------------------------------
def _forge(path, namespace: str, edit) -> None:
    """Edit the entry at ``path`` by hand and recompute its digest as a plain SHA-256, the way it used to be made."""
    blob = json.loads(path.read_text())
    edit(blob["payload"])
    canonical = json.dumps(blob["payload"], sort_keys=True, default=str).encode()
    (field,) = set(blob) - {"payload"}
    blob[field] = hashlib.sha256(namespace.encode() + b"\0" + path.stem.encode() + b"\0" + canonical).hexdigest()
    path.write_text(json.dumps(blob))


def test_an_entry_forged_with_a_recomputed_sha256_is_not_trusted(tmp_path):
    c = Cache(tmp_path)
    c.put_json("n", "k", {"value": 1})
    assert c.get_json("n", "k") == {"value": 1}
    _forge(tmp_path / "n" / "k.json", "n", lambda p: p.update(value=2))
    assert c.get_json("n", "k") is None


def test_the_secret_is_private_made_once_and_binds_entries_to_their_cache(tmp_path):
    old = os.umask(0o022)
    try:
        a = Cache(tmp_path / "a")
        a.put_json("n", "k", {"value": 1})
    finally:
        os.umask(old)
    secret = tmp_path / "a" / SECRET
    assert stat.S_IMODE(secret.stat().st_mode) == 0o600 and len(secret.read_bytes()) == 32
    assert Cache(tmp_path / "a").get_json("n", "k") == {"value": 1}   # another instance (a later run): the same secret
    assert secret.read_bytes() == (tmp_path / "a" / SECRET).read_bytes()
    b = Cache(tmp_path / "b")
    b.put_json("n", "other", {"value": 0})
    (tmp_path / "b" / "n" / "k.json").write_text((tmp_path / "a" / "n" / "k.json").read_text())
    assert b.get_json("n", "k") is None            # an entry copied from another cache: another secret
    secret.unlink()                                 # a missing secret: every old entry is untrusted
    assert a.get_json("n", "k") is None and len(secret.read_bytes()) == 32
    assert not [p for p in (tmp_path / "a").iterdir() if p.name.endswith(".tmp")]


@pytest.mark.parametrize("damage", ["a directory", "short"])
def test_an_unreadable_secret_turns_the_cache_off_with_one_warning(tmp_path, damage):
    c = Cache(tmp_path)
    c.put_json("n", "k", {"value": 1})
    secret = tmp_path / SECRET
    secret.unlink()
    secret.mkdir() if damage == "a directory" else secret.write_bytes(b"short")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert Cache(tmp_path).get_json("n", "k") is None
        Cache(tmp_path).put_json("n", "k2", {"value": 2})
        assert Cache(tmp_path).get_json("n", "k2") is None
    assert len([w for w in caught if "not usable" in str(w.message)]) == 1
    assert not (tmp_path / "n" / "k2.json").exists()


@pytest.mark.parametrize("how", ["root under a file", "namespace is a file", "entry is a directory"])
def test_an_unusable_cache_warns_once_per_process(tmp_path, how):
    """Each failing entry warned again (one warning per claim); now the first failure turns the cache off."""
    root = tmp_path / "cache"
    if how == "root under a file":
        tmp_path.joinpath("file").write_text("x")
        root = tmp_path / "file" / "cache"
    elif how == "namespace is a file":
        root.mkdir()
        (root / "n").write_text("x")
    else:
        for k in "abc":
            (root / "n" / f"{k}.json").mkdir(parents=True)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for k in "abc":
            c = Cache(root)
            assert c.get_json("n", k) is None
            c.put_json("n", k, {"value": k})
            with c.lock("n", [k]):
                pass
            c.put_npz("h", k, x=[1.0])
    assert len([w for w in caught if "not usable" in str(w.message)]) == 1, [str(w.message) for w in caught]


def test_an_empty_verify_cache_is_unset_not_the_current_directory(tmp_path):
    import subprocess
    import sys
    env = {**os.environ, "VERIFY_CACHE": ""}
    out = subprocess.run([sys.executable, "-c", "from verify.core.cache import DEFAULT_ROOT; print(DEFAULT_ROOT)"],
                         cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60, check=True).stdout.strip()
    assert out == str(ROOT / ".cache")


def test_an_exclusive_write_never_replaces(tmp_path):
    """How the secret is made: of two first writers one wins, and neither sees half a file."""
    from verify.core.io import write_bytes_atomic
    target = tmp_path / "s"
    assert write_bytes_atomic(target, b"first", mode=0o600, replace=False) is True
    assert write_bytes_atomic(target, b"second", mode=0o600, replace=False) is False
    assert target.read_bytes() == b"first" and [p.name for p in tmp_path.iterdir()] == ["s"]


def test_a_runs_cache_reaches_every_cache_made_without_a_root(monkeypatch, tmp_path):
    """``--no-cache`` (``cache_dir=None``) and a run's own cache directory once reached only the claim records: the
    OCP batches and the HJI fields kept reading and writing ``.cache/``. Every ``Cache()`` now follows the run's."""
    import verify.core.runner as runner
    from verify.core import Claim, Outcome, Registry, Status
    from verify.core.cache import DEFAULT_ROOT, current_run_root, run_root
    from verify.core.runner import RunConfig, run_claims
    from verify.paper.params import DEFAULTS
    seen = []

    def check(ctx):
        c = Cache()   # as the OCP and HJI modules make theirs, once, at import
        seen.append(c.root)
        c.put_json("solves", c.key("solves", {"n": 1}), {"x": 1})
        out = Outcome()
        out.method("m", Status.CERTIFIED, "fine")
        return out
    reg = Registry()
    reg.add(Claim("a", "A", "Eq. (1)", "a", "S", methods=("m",), expected=Status.CERTIFIED, check=check))
    monkeypatch.setattr(runner, "_load_checks", lambda: reg)
    for cache_dir in (None, tmp_path / "run-cache"):
        run_claims(RunConfig(params=DEFAULTS, jobs=1, cache_dir=cache_dir, figure_dir=tmp_path, progress=False))
    assert seen == [None, tmp_path / "run-cache"]
    assert list((tmp_path / "run-cache" / "solves").glob("*.json"))
    assert current_run_root() == DEFAULT_ROOT   # the run's root ends with the run
    with run_root(None):
        import verify.paper.game.hji as hji
        import verify.paper.claims.optimal_control as oc
        assert not hji.CACHE.enabled and not oc._CACHE.enabled


def test_a_child_interpreter_follows_the_run_s_cache(tmp_path):
    """The level-set solver runs in a fresh interpreter: under --no-cache it must not read derivations from the default
    cache, and with a run's own cache directory it uses that one."""
    import os
    import subprocess
    import sys
    from verify.core.cache import child_env, run_root
    probe = [sys.executable, "-c", "from verify.core.cache import Cache; c = Cache(); print(c.enabled, c.root)"]
    with run_root(None):
        off = subprocess.run(probe, env=child_env(os.environ), capture_output=True, text=True, check=True).stdout.split()
    with run_root(tmp_path):
        on = subprocess.run(probe, env=child_env(os.environ), capture_output=True, text=True, check=True).stdout.split()
    assert off == ["False", "None"]
    assert on == ["True", str(tmp_path)]
