"""Imports at the top unless a comment says why not (issue 25, item 7).

Every ``import``/``from ... import`` inside a function of ``verify/**/*.py`` carries a comment on one of its
lines or on the line just above (``# lazily: only the checks that draw load matplotlib``). A module whose
function-level imports are all lazy for one reason may instead say so once, at module level, in a line comment
containing ``lazy imports:`` (the benchmarks, which import what they measure; the HJI worker, which loads JAX
only after pinning its core).
"""
from __future__ import annotations

import ast
import io
import tokenize
from pathlib import Path

from verify.core.io import ROOT

MARKER = "lazy imports:"


def _comments(source: str) -> dict[int, str]:
    """Line number -> the text of the comment on that line."""
    return {tok.start[0]: tok.string for tok in tokenize.generate_tokens(io.StringIO(source).readline)
            if tok.type == tokenize.COMMENT}


def _function_imports(tree: ast.AST) -> list[ast.stmt]:
    """Every import statement inside a function (at any depth), once each."""
    found: dict[int, ast.stmt] = {}
    for fn in ast.walk(tree):
        if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for node in ast.walk(fn):
                if isinstance(node, (ast.Import, ast.ImportFrom)):
                    found[id(node)] = node
    return sorted(found.values(), key=lambda n: n.lineno)


def _module_declares_lazy(tree: ast.Module, comments: dict[int, str]) -> bool:
    """A line comment containing :data:`MARKER` outside every function and class (a module-level statement)."""
    inside = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            inside.update(range(node.lineno, node.end_lineno + 1))
    return any(MARKER in text and line not in inside for line, text in comments.items())


def uncommented_imports(source: str, name: str = "<string>") -> list[str]:
    """``name:line: source line`` of each function-level import with no comment on its lines or the line above,
    unless the module declares its function-level imports lazy (:data:`MARKER`)."""
    tree = ast.parse(source, filename=name)
    comments = _comments(source)
    if _module_declares_lazy(tree, comments):
        return []
    lines = source.splitlines()
    return [f"{name}:{n.lineno}: {lines[n.lineno - 1].strip()}" for n in _function_imports(tree)
            if not any(line in comments for line in range(n.lineno - 1, n.end_lineno + 1))]


def test_function_level_imports_say_why():
    bad = []
    for path in sorted((ROOT / "verify").rglob("*.py")):
        bad += uncommented_imports(path.read_text(encoding="utf-8"), str(path.relative_to(ROOT)))
    assert not bad, "function-level imports without a comment saying why (move them to the top):\n" + "\n".join(bad)


def test_only_the_benchmarks_and_the_hji_worker_declare_a_whole_module_lazy():
    declared = []
    for path in sorted((ROOT / "verify").rglob("*.py")):
        source = path.read_text(encoding="utf-8")
        if _module_declares_lazy(ast.parse(source), _comments(source)):
            declared.append(Path(path).relative_to(ROOT).as_posix())
    assert declared == ["verify/paper/bench.py", "verify/paper/game/_hji_worker.py"], declared


def test_the_check_finds_an_uncommented_import():
    src = '''
import os


def top():
    return os.sep


def bare():
    import json
    return json


def explained():
    import numpy as np   # lazily: only this path needs NumPy
    return np


def explained_above():
    # lazily: SciPy loads slowly
    from scipy import optimize
    return optimize


def multi_line():
    from math import (pi,
                      tau)  # lazily: a comment on any line of the statement counts
    return pi, tau


class Holder:
    def method(self):
        def inner():
            from fractions import Fraction
            return Fraction
        return inner
'''
    assert uncommented_imports(src) == ["<string>:10: import json", "<string>:34: from fractions import Fraction"]
    # a comment two lines above does not count
    assert uncommented_imports("def f():\n    # why\n    x = 1\n    import json\n    return json, x\n") == [
        "<string>:4: import json"]
    # a module-level declaration covers the whole module; the same words inside a function do not
    assert uncommented_imports("# lazy imports: the subjects are imported by their benchmarks\n" + src) == []
    inside = "def g():\n    # lazy imports: not a module-level statement\n    return 1\n\n\ndef h():\n    import json\n    return json\n"
    assert uncommented_imports(inside) == ["<string>:7: import json"]
