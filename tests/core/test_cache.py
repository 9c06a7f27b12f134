"""The one cache (``verify.core.cache``): keys follow the code that computes an entry, and nothing untrusted is read."""
from __future__ import annotations

import json
import os
import stat

import pytest

from verify.core.cache import Cache, code_digest, module_closure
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
