"""Claim modules compute nothing another claim imports (issue 25, item 3).

A computation two claims share lives in the game or certificate layers (``verify.paper.game``,
``verify.paper.certify``, ``verify.paper.ocp``); a claim module imports, of the claims package, only its helper
modules: ``_common``, ``_power``, ``_spec`` and ``catalogue``. Every import counts, at the top or inside a function
(parsed statically, relative imports resolved).
"""
from __future__ import annotations

import ast

from verify.core.io import ROOT

CLAIMS = "verify.paper.claims"
CLAIMS_DIR = ROOT / "verify" / "paper" / "claims"
HELPERS = {f"{CLAIMS}._common", f"{CLAIMS}._power", f"{CLAIMS}._spec", f"{CLAIMS}.catalogue"}


def _claim_imports(path) -> set[str]:
    """The modules of the claims package (other than the package itself) that the file at ``path`` imports."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:   # relative to the claims package
                base = ".".join(CLAIMS.split(".")[:len(CLAIMS.split(".")) - (node.level - 1)] + ([base] if base else []))
            # `from verify.paper.claims import geometry` imports the submodule geometry
            names = [f"{base}.{a.name}" for a in node.names] if base == CLAIMS else [base]
        else:
            continue
        for n in names:
            if n.startswith(CLAIMS + "."):
                found.add(".".join(n.split(".")[:4]))
    return found


def claim_modules() -> list:
    """The claim modules: every public module of the claims package but the catalogue."""
    return sorted(p for p in CLAIMS_DIR.glob("*.py") if not p.name.startswith("_") and p.stem != "catalogue")


def test_there_are_claim_modules():
    names = {p.stem for p in claim_modules()}
    assert {"appendix", "image", "section5", "value"} <= names, names


def test_no_claim_module_imports_another():
    bad = {}
    for path in sorted(CLAIMS_DIR.glob("*.py")):
        if path.name == "__init__.py":
            continue
        other = sorted(_claim_imports(path) - HELPERS - {f"{CLAIMS}.{path.stem}"})
        if other:
            bad[path.name] = other
    assert not bad, f"claim modules importing other claim modules (move the shared computation down): {bad}"


def test_the_scan_sees_a_claim_import(tmp_path):
    f = tmp_path / "toy.py"
    f.write_text("from verify.paper.claims._common import tex\n"
                 "def g():\n    from verify.paper.claims.value import x\n"
                 "from . import geometry\nfrom ._spec import claim\n", encoding="utf-8")
    assert _claim_imports(f) == {f"{CLAIMS}._common", f"{CLAIMS}.value", f"{CLAIMS}.geometry", f"{CLAIMS}._spec"}
