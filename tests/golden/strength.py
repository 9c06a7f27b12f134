"""The strength pins of the catalogue, derived from actual runs (issue 27, item 6): never typed by hand.

Every check is seeded, so a run's sample counts and power figures are what the catalogue pins as floors
(:data:`verify.core.STRENGTH_RULE`): a shrunk sample, a dropped case or a loosened tolerance falls below them::

    python -m verify --quick --no-pdf --json Q.json ; python -m verify --no-pdf --json D.json
    python tests/golden/strength.py Q.json D.json            # print each claim's samples=, power=, tolerance=, coverage=
    python tests/golden/strength.py Q.json D.json --check    # exit 1 where the catalogue's pins differ from the runs
    python tests/golden/strength.py Q.json D.json --apply    # write them into the claim(...) calls

The sample floor of a method is its count in the run (0 where it did not run at that depth: nothing to pin); the
power floor of an object is its smallest detected displacement (``none``: not detected on the ladder, not pinned;
the integer counts some power entries record beside the displacements are no displacement and are left out).
A method's tolerance and coverage pins are the ``tolerance`` and ``coverage`` it reported in the run, measured
(``verify.core.coverage``): a span pinned as ``"min:max"``, a set as ``"a,b"``, a number as it is, 10 significant
digits (the rule's slack is 1e-9 relative). A claim's runs can be partial (``--only``): only the claims in both are
derived, checked or written.
A depth's value is written as an override (``|quick=``) only where it differs from the default run's.
"""
from __future__ import annotations

import argparse
import ast
import json
import sys
from pathlib import Path
from typing import Any, Mapping

ROOT = Path(__file__).resolve().parents[2]


def _claims(path: Path) -> Mapping[str, Any]:
    return json.loads(path.read_text())["claims"]


def _ran(rec: Mapping[str, Any]) -> dict[str, Mapping[str, Any]]:
    return {m["name"]: m for m in rec.get("methods") or () if m.get("status") != "skipped"}


def _eps(value: Any) -> str:
    return "none" if value is None else f"{value:.4g}"


def _displacement(value: Any, entry: Mapping[str, Any]) -> bool:
    """Whether a power entry's field is a displacement (``None``: none detected; a float on the ladder), not one of
    the counts some entries record beside them (``grid_points``, ``states_per_pair``: integers, off the ladder)."""
    hi = (entry.get("ladder") or {}).get("hi", float("inf"))
    return value is None or (isinstance(value, float) and value <= hi * (1 + 1e-9))


def observed(quick: Mapping[str, Any], default: Mapping[str, Any], sampled: Mapping[str, tuple[str, ...]]
             ) -> dict[str, tuple[str, dict[str, dict[str, str]]]]:
    """``claim -> (samples spec, power spec)`` as :func:`verify.paper.claims._spec.claim` takes them, from the
    quick and default runs' claim records; ``sampled`` names each claim's sampled methods."""
    out = {}
    for cid, names in sampled.items():
        if cid not in quick or cid not in default:
            continue
        runs = {"default": default[cid], "quick": quick[cid]}
        tokens = []
        for name in names:
            n = {d: (_ran(rec).get(name) or {}).get("samples") or 0 for d, rec in runs.items()}
            tokens.append(f"{name}={n['default']}" + (f"|quick={n['quick']}" if n["quick"] != n["default"] else ""))
        power: dict[str, dict[str, str]] = {}
        figures = {d: (rec.get("evidence") or {}).get("power") or {} for d, rec in runs.items()}
        for method in dict.fromkeys([*figures["default"], *figures["quick"]]):
            entries = {d: figures[d].get(method) or {} for d in runs}
            objects = dict.fromkeys(k for d in ("default", "quick") for k, v in entries[d].items()
                                    if k not in ("samples", "seconds", "ladder", "meaning") and _displacement(v, entries[d]))
            for obj in objects:
                v = {d: _eps(entries[d].get(obj)) for d in runs}
                power.setdefault(method, {})[obj] = v["default"] + (f"|quick={v['quick']}" if v["quick"] != v["default"]
                                                                     else "")
        out[cid] = (" ".join(tokens), power, *(_bounds(runs, key) for key in ("tolerance", "coverage")))
    return out


def _bounds(runs: Mapping[str, Mapping[str, Any]], key: str) -> dict[str, dict[str, str]]:
    """``{method: {name: "default word|quick=word"}}`` of the ``key`` (``tolerance``, ``coverage``) figures the methods
    reported in the runs (a figure missing at one depth: that method did not run or measure there, not pinned there)."""
    from verify.paper.claims._spec import coverage_word
    ran = {d: _ran(rec) for d, rec in runs.items()}
    out: dict[str, dict[str, str]] = {}
    for method in dict.fromkeys([*ran["default"], *ran["quick"]]):
        figs = {d: (ran[d].get(method) or {}).get(key) or {} for d in runs}
        for name in dict.fromkeys([*figs["default"], *figs["quick"]]):
            w = {d: coverage_word(figs[d][name]) if name in figs[d] else None for d in runs}
            if w["default"] is None:   # measured at quick only: pinned at quick only
                out.setdefault(method, {})[name] = f"|quick={w['quick']}"
            else:
                out.setdefault(method, {})[name] = w["default"] + (
                    f"|quick={w['quick']}" if w["quick"] is not None and w["quick"] != w["default"] else "")
    return out


def pinned(claim) -> tuple[str, dict[str, dict[str, str]], dict[str, dict[str, str]], dict[str, dict[str, str]]]:
    """A registered claim's pins in the same form as :func:`observed` (to compare them)."""
    from verify.paper.claims._spec import coverage_word
    quick_s = claim.sample_floors_for("quick")
    tokens = [f"{n}={k}" + (f"|quick={quick_s[n]}" if quick_s.get(n, k) != k else "") for n, k in claim.sample_floors]
    d, q = claim.power_floors_for("default"), claim.power_floors_for("quick")
    power = {m: {o: _eps(e) + (f"|quick={_eps(q[m][o])}" if _eps(q[m][o]) != _eps(e) else "") for o, e in objs.items()}
             for m, objs in d.items()}
    bounds = []
    for base, at in ((claim.tolerance_pins, claim.tolerance_pins_at), (claim.coverage_pins, claim.coverage_pins_at)):
        words: dict[str, dict[str, str]] = {}
        for m, n, v in base:
            words.setdefault(m, {})[n] = coverage_word(v)
        for d, m, n, v in at:
            if d == "quick":
                words.setdefault(m, {})[n] = words.get(m, {}).get(n, "") + f"|quick={coverage_word(v)}"
        bounds.append(words)
    return (" ".join(tokens), power, *bounds)


def _source(samples: str, power: Mapping[str, Mapping[str, str]], indent: str,
            tolerance: Mapping[str, Mapping[str, str]] | None = None,
            coverage: Mapping[str, Mapping[str, str]] | None = None) -> str:
    """The ``samples=``, ``power=``, ``tolerance=`` and ``coverage=`` arguments as source, one object a line."""
    out = f"samples={json.dumps(samples)}"
    for kw, spec in (("power", power), ("tolerance", tolerance), ("coverage", coverage)):
        if spec:
            body = "".join(f"\n{indent}    {json.dumps(m)}: {{"
                           + "".join(f"\n{indent}        {json.dumps(o)}: {json.dumps(v)}," for o, v in objs.items())
                           + f"\n{indent}    }}," for m, objs in spec.items())
            out += f",\n{indent}{kw}={{{body}\n{indent}}}"
    return out


def apply(specs: Mapping[str, tuple]) -> list[str]:
    """Write ``samples=``, ``power=``, ``tolerance=`` and ``coverage=`` into each claim's ``claim(...)`` call
    (replacing those there); the files changed."""
    changed = []
    for path in sorted((ROOT / "verify" / "paper" / "claims").glob("*.py")):
        text = path.read_text()
        tree = ast.parse(text)
        edits = []   # (start offset, end offset, replacement)
        offsets = [0]
        for line in text.splitlines(keepends=True):
            offsets.append(offsets[-1] + len(line))

        def at(lineno, col):
            return offsets[lineno - 1] + col
        for node in ast.walk(tree):
            if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "claim"
                    and node.args and isinstance(node.args[0], ast.Constant) and node.args[0].value in specs):
                continue
            indent = " " * (node.col_offset + 6)
            new = _source(*specs[node.args[0].value][:2], indent, *specs[node.args[0].value][2:])
            old = [k for k in node.keywords if k.arg in ("samples", "power", "tolerance", "coverage")]
            if old:
                first, last = min(old, key=lambda k: (k.lineno, k.col_offset)), max(
                    old, key=lambda k: (k.end_lineno, k.end_col_offset))
                edits.append((at(first.lineno, first.col_offset), at(last.end_lineno, last.end_col_offset), new))
            else:
                end = at(node.end_lineno, node.end_col_offset) - 1   # the closing parenthesis
                edits.append((end, end, f",\n{indent}{new}"))
        for start, end, new in sorted(edits, reverse=True):
            text = text[:start] + new + text[end:]
        if edits:
            path.write_text(text)
            changed.append(str(path.relative_to(ROOT)))
    return changed


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("quick", type=Path, help="results.json of a --quick run at the paper's parameters")
    ap.add_argument("default", type=Path, help="results.json of a default run at the paper's parameters")
    ap.add_argument("--check", action="store_true", help="compare with the catalogue's pins, exit 1 on a difference")
    ap.add_argument("--apply", action="store_true", help="write the pins into the claim(...) calls")
    args = ap.parse_args(argv)
    from verify.core import REGISTRY, load_claims
    load_claims()
    sampled = {c.id: c.sampled for c in REGISTRY if c.sampled or c.power_floors}
    specs = observed(_claims(args.quick), _claims(args.default), sampled)
    if args.apply:
        print("\n".join(apply(specs)))
        return 0
    bad = 0
    for cid, spec in specs.items():
        if args.check:
            if pinned(REGISTRY[cid]) != spec:
                bad += 1
                print(f"{cid}: pinned {pinned(REGISTRY[cid])}\n{' ' * len(cid)}  observed {spec}")
        else:
            print(f"{cid}: {_source(*spec[:2], '', *spec[2:])}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
