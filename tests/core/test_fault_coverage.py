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
