"""Compare two ``results.json`` files: the golden comparison of a refactor (a refactor changes no verdict).

``python -m verify.core.compare BEFORE.json AFTER.json [--ignore ID ...] [--rtol 1e-9]`` prints every difference
in claim statuses, method statuses and details, errata and evidence, and exits 1 when there is one. Timings are
left out: keys that name a duration or a cache hit (:data:`TIMING_KEYS`, and any key that starts with ``seconds`` or
ends in ``seconds``, ``_s``, ``_ms``, ``_us``, ``from_cache``), and
durations written into text (``12.3 s``, ``0.4 ms``). Floats are equal when ``|a - b| <= rtol * max(1, |a|, |b|)``.
Everything else must be equal exactly: a key present on one side only is a difference. A refactor that moves
modules changes the module paths evidence texts quote: ``--renames FILE`` (lines ``OLD NEW``) rewrites them in the
*before* run's texts first (longest first, at name boundaries; as dotted names and as file paths).
"""
from __future__ import annotations

import argparse
import json
import math
import re
import sys
from pathlib import Path
from typing import Any, Iterator

__all__ = ["compare_results", "main", "TIMING_KEYS"]

#: evidence keys that hold wall-clock durations or machine facts, not results
TIMING_KEYS = frozenset({"seconds", "elapsed", "wall", "wall_time", "cpu_seconds", "timing", "timings", "cached",
                         "time_per_decision", "per_decision", "environment", "figure_dir",
                         "memoized", "from_cache"})   # whether an in-process or disk cache served it: scheduling
#: claim-record keys compared (the metadata is the catalogue's and compared through it)
_RECORD_KEYS = ("status", "expected", "expected_methods", "methods", "evidence", "errata", "figures", "skip_reason",
                "error")
_DURATION = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?\s*(?:s|ms|us|µs|min|seconds?)\b")


def _is_timing_key(key: str) -> bool:
    k = str(key).lower()
    return k in TIMING_KEYS or k.startswith("seconds") or k.endswith(("seconds", "_s", "_ms", "_us", "from_cache"))


def _text(s: str) -> str:
    return _DURATION.sub("<duration>", s)


def _renamed(value: Any, renames: tuple[tuple[str, str], ...]) -> Any:
    """``value`` with each ``OLD`` dotted name in its strings replaced by ``NEW`` (longest first)."""
    if not renames:
        return value
    if isinstance(value, str):
        for old, new in renames:   # the dotted module name, and its file path
            value = re.sub(r"(?<![\w.])" + re.escape(old) + r"(?![\w])", new, value)
            value = re.sub(r"(?<![\w/])" + re.escape(old.replace(".", "/")) + r"(?![\w])", new.replace(".", "/"), value)
        return value
    if isinstance(value, dict):
        return {k: _renamed(v, renames) for k, v in value.items()}
    if isinstance(value, list):
        return [_renamed(v, renames) for v in value]
    return value


def _diff(a: Any, b: Any, path: str, rtol: float) -> Iterator[str]:
    if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None:
        if a != b:
            yield f"{path}: {a!r} != {b!r}"
        return
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        fa, fb = float(a), float(b)
        if math.isnan(fa) and math.isnan(fb):
            return
        if not (fa == fb or abs(fa - fb) <= rtol * max(1.0, abs(fa), abs(fb))):
            yield f"{path}: {a!r} != {b!r}"
        return
    if isinstance(a, str) and isinstance(b, str):
        if _text(a) != _text(b):
            yield f"{path}: {a[:160]!r} != {b[:160]!r}"
        return
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b), key=str):
            if _is_timing_key(k):
                continue
            if k not in a or k not in b:
                yield f"{path}.{k}: only in {'after' if k not in a else 'before'}"
                continue
            yield from _diff(a[k], b[k], f"{path}.{k}", rtol)
        return
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield f"{path}: {len(a)} items != {len(b)} items"
            return
        for i, (x, y) in enumerate(zip(a, b)):
            yield from _diff(x, y, f"{path}[{i}]", rtol)
        return
    if a != b:
        yield f"{path}: {type(a).__name__} {a!r:.80} != {type(b).__name__} {b!r:.80}"


def compare_results(before: dict, after: dict, ignore: tuple[str, ...] = (), rtol: float = 1e-9,
                    renames: tuple[tuple[str, str], ...] = ()) -> list[str]:
    """Every difference between two runs' records, as ``path: before != after`` lines (empty: the same verdicts).

    Parameters
    ----------
    before, after : dict
        Two parsed ``results.json`` documents.
    ignore : tuple of str
        Claim ids left out (for example a claim registered between the two runs).
    rtol : float
        The relative tolerance of float comparisons (against ``max(1, |a|, |b|)``).
    renames : tuple of (str, str)
        Module paths moved between the runs: ``OLD`` in the before run's texts reads as ``NEW``.
    """
    out: list[str] = []
    before = _renamed(before, tuple(sorted(renames, key=lambda r: -len(r[0]))))
    ca = {k: v for k, v in before.get("claims", {}).items() if k not in ignore}
    cb = {k: v for k, v in after.get("claims", {}).items() if k not in ignore}
    for cid in sorted(set(ca) ^ set(cb)):
        out.append(f"claims.{cid}: only in {'after' if cid in cb else 'before'}")
    for cid in [c for c in ca if c in cb]:
        ra, rb = ca[cid], cb[cid]
        for key in _RECORD_KEYS:
            out.extend(_diff(ra.get(key), rb.get(key), f"claims.{cid}.{key}", rtol))
    keep = lambda errs: [e for e in errs if e.get("claim") not in ignore]  # noqa: E731
    out.extend(_diff(keep(before.get("errata", [])), keep(after.get("errata", [])), "errata", rtol))
    out.extend(_diff(before.get("parameters"), after.get("parameters"), "parameters", rtol))
    return out


def main(argv: list[str] | None = None) -> int:
    """``python -m verify.core.compare BEFORE AFTER``: print the differences; exit 1 when there is one."""
    ap = argparse.ArgumentParser(prog="python -m verify.core.compare", description=__doc__.splitlines()[0])
    ap.add_argument("before", type=Path)
    ap.add_argument("after", type=Path)
    ap.add_argument("--ignore", nargs="*", default=[], metavar="ID", help="claim ids to leave out")
    ap.add_argument("--rtol", type=float, default=1e-9)
    ap.add_argument("--renames", type=Path, metavar="FILE", help="lines 'OLD NEW': module paths moved between the runs")
    args = ap.parse_args(argv)
    renames = tuple(tuple(line.split()[:2]) for line in args.renames.read_text().splitlines()
                    if line.strip() and not line.startswith("#")) if args.renames else ()
    diffs = compare_results(json.loads(args.before.read_text()), json.loads(args.after.read_text()),
                            tuple(args.ignore), args.rtol, renames)
    for d in diffs:
        print(d)
    print(f"{len(diffs)} difference(s) between {args.before} and {args.after}")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
