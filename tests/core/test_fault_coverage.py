"""The fault harness's claim selection (issue 27, item 8): a fault reaches the claims whose run executed a statement
its snippet overlaps; a body's fault does not reach every claim that merely imports the module; a file that is not
Python reaches every claim; tied claims come together."""
from verify.core.fault_coverage import claims_reaching, snippet_statements

SOURCE = '''"""A module."""
LIMIT = 3


@decorate
def area(r):
    """The disc's area."""
    a = 3.14159 * r * r
    if a > LIMIT:
        a = min(a,
                100.0)
    return a


def unused(x):
    return -x
'''


def test_a_body_line_is_its_own_statement_and_a_header_is_the_header():
    assert snippet_statements(SOURCE, "a = 3.14159 * r * r") == {8}
    assert snippet_statements(SOURCE, "if a > LIMIT:") == {9}                 # not the body under it
    assert snippet_statements(SOURCE, "100.0)") == {10, 11}                    # a continuation line: the statement
    assert snippet_statements(SOURCE, "def area(r):") == {5, 6}                # the header, decorator included
    assert snippet_statements(SOURCE, "LIMIT = 3\n") == {2}
    assert snippet_statements(SOURCE, '"""The disc\'s area."""') == {7}       # a docstring is a statement
    assert snippet_statements("x = (\n", "x") is None                          # not Python: no statement to say


def test_a_fault_reaches_the_claims_that_ran_its_statement():
    path = "verify/m.py"
    cmap = {"a": {path: [2, 5, 6, 8, 9, 12]}, "b": {path: [2, 5, 6, 8, 9, 10, 12]}, "c": {path: [2, 5, 6, 15]},
            "d": {"verify/other.py": [1]}}
    ties = {"a": (), "b": (), "c": (), "d": ()}
    assert claims_reaching(path, SOURCE, "a = 3.14159 * r * r", cmap, ties) == ["a", "b"]
    assert claims_reaching(path, SOURCE, "100.0)", cmap, ties) == ["b"]              # only b took the branch
    assert claims_reaching(path, SOURCE, "return -x", cmap, ties) == []            # no claim calls it
    assert claims_reaching(path, SOURCE, "LIMIT = 3", cmap, ties) == ["a", "b", "c"]  # module level: every importer
    assert claims_reaching("reports/templates/t.tex.j2", "x", "x", cmap, ties) is None   # not Python: every claim
    # a corrected statement and its claim come together (the erratum rule judges both in one run)
    tied = {"a": (), "b": (), "c": (), "d": ("b",)}
    assert claims_reaching(path, SOURCE, "100.0)", cmap, tied) == ["b", "d"]
    assert claims_reaching("verify/other.py", "y = 1\n", "y = 1", cmap, tied) == ["b", "d"]


def test_a_run_is_compared_with_another_fault_by_fault():
    from verify.core.faults import compare_runs
    full = {"code_hash": "abc", "faults": [{"id": "f1", "outcome": "detected"}, {"id": "f2", "outcome": "detected"},
                                           {"id": "f3", "outcome": "survived"}, {"id": "f4", "outcome": "timeout"}]}
    sel = {"faults": [{"id": "f1", "outcome": "detected"}, {"id": "f2", "outcome": "survived"},
                      {"id": "f3", "outcome": "detected"}, {"id": "f5", "outcome": "detected"}]}
    check = compare_runs(sel, full, "full.json")
    assert check["compared"] == 3 and check["lost"] == ["f2"] and check["gained"] == ["f3"]
    assert check["against"] == "full.json" and check["against_code_hash"] == "abc"


def test_a_line_only_a_run_of_several_claims_takes_reaches_every_claim():
    from verify.core.fault_coverage import RUN
    path = "verify/core/pool.py"
    source = "def submit(x):\n    return x\n\n\ndef run(xs):\n    return [submit(x) for x in xs]\n"
    cmap = {"a": {path: [1, 2, 5]}, "b": {path: [1, 5]}, RUN: {path: [1, 2, 5, 6]}}
    assert claims_reaching(path, source, "return [submit(x) for x in xs]", cmap, {}) is None   # the pool's own line
    assert claims_reaching(path, source, "    return x", cmap, {}) == ["a"]                     # a claim's line


def test_a_coverage_run_that_does_not_finish_keeps_no_map(tmp_path, monkeypatch):
    """A probe that crashes measures part of a run: its lines would hide faults, so the map refuses it."""
    import pytest
    from verify.core import fault_coverage
    monkeypatch.setenv("VERIFY_CACHE", str(tmp_path))
    with pytest.raises(RuntimeError, match="finished 0 of 1 claims"):
        fault_coverage._claim_lines("verify.paper.faults", ["no-such-claim"], fault_coverage.ROOT, 120.0, 1)


def _tree(tmp_path, files):
    for rel, text in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    return tmp_path


MOD = '''"""Constants: LIMIT is read by area and, through DOUBLE, by twice."""
LIMIT = 3
DOUBLE = 2 * LIMIT
UNREAD = 7


def area(r, scale=1.0):
    a = 3.14159 * r * r * scale
    if a > LIMIT:
        a = LIMIT
    return a


def twice():
    return DOUBLE


@decorate("x")
def decorated():
    return 1
'''
USER = '''from verify.m import LIMIT
import verify.m as m


def bound():
    return LIMIT + 1


def by_name():
    return getattr(m, "UNREAD")
'''


def test_a_statement_run_at_import_reaches_the_claims_that_read_what_it_binds(tmp_path):
    """A module constant or a function's header runs in every claim that imports the module; it acts only where the
    constant is read (here, in another module too, and through another constant) or the function is called."""
    root = _tree(tmp_path, {"verify/m.py": MOD, "verify/user.py": USER})
    m, u = "verify/m.py", "verify/user.py"
    imported = [2, 3, 4, 7, 14, 18, 19]
    cmap = {"area": {m: imported + [8, 9, 10, 11]}, "twice": {m: imported + [15]},
            "bound": {m: imported, u: [1, 2, 5, 9, 6]}, "none": {m: imported},
            "name": {m: imported, u: [1, 2, 5, 9, 10]}}
    ties = {c: () for c in cmap}

    def reach(old, path=m):
        return claims_reaching(path, (root / path).read_text(), old, cmap, ties, root=root)
    assert claims_reaching(m, MOD, "LIMIT = 3", cmap, ties) == list(cmap)       # without the tree: every importer
    assert reach("LIMIT = 3") == ["area", "twice", "bound"]     # read in area, via DOUBLE in twice, imported by user
    assert reach("DOUBLE = 2 * LIMIT") == ["twice"]
    assert reach("def area(r, scale=1.0):") == ["area"]        # a default acts when the function is called
    assert reach("UNREAD = 7") == ["name"]                     # a name in a string (getattr) is a read
    assert reach('@decorate("x")') == list(cmap)               # a decorator rebinds at import: not followed
    renamed = USER.replace("from verify.m import LIMIT", "from verify.m import LIMIT as L")
    root2 = _tree(tmp_path / "r2", {"verify/m.py": MOD, "verify/user.py": renamed})
    assert claims_reaching(m, MOD, "LIMIT = 3", cmap, ties, root=root2) == list(cmap)   # read as L: not followed
    unread = MOD.replace("UNREAD = 7", "UNREAD = 7\nNOBODY = 1")
    root3 = _tree(tmp_path / "r3", {"verify/m.py": unread, "verify/user.py": USER})
    cmap3 = {c: {f: ([x + (x > 4) for x in ls] if f == m else ls) for f, ls in v.items()} for c, v in cmap.items()}
    cmap3 = {c: {f: (ls + [5] if f == m else ls) for f, ls in v.items()} for c, v in cmap3.items()}
    assert claims_reaching(m, unread, "NOBODY = 1", cmap3, ties, root=root3) == list(cmap)   # read by none: its runners
    deco = MOD.replace('@decorate("x")', "@decorate(LIMIT)")
    root4 = _tree(tmp_path / "r4", {"verify/m.py": deco, "verify/user.py": USER})
    assert claims_reaching(m, deco, "LIMIT = 3", cmap, ties, root=root4) == list(cmap)   # read by a decorator: all
