"""The golden comparison of a redesign: a refactor changes no verdict.

Record the runs on a clean clone before the change, record them again after, compare::

    python tests/golden/golden.py record BEFORE_DIR      # on the old checkout (about 15 min on 2 cores)
    python tests/golden/golden.py record AFTER_DIR       # on the new one
    python tests/golden/golden.py compare BEFORE_DIR AFTER_DIR [--ignore ID ...] [--renames FILE]

The runs are the ``--quick`` and the default depth at the paper's parameters and at two edge files
(``../shared/params/edge/p03_b_small.toml``, ``p12_random1.toml``), each with ``--no-pdf --no-cache``. The
comparison is :mod:`verify.core.compare` per run (claim statuses, method statuses and details, errata, evidence;
floats to 1e-9; timings and cache-hit flags aside); ``--renames`` reads the module paths a move changed (for issue
25: ``tests/golden/issue-25-renames.txt``). Exit 1 when any run differs.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EDGE = ROOT.parent / "shared" / "params" / "edge"
#: (name, parameter file or None for the paper's) x depth flags
RUNS = [(name, params, depth, flags)
        for name, params in (("paper", None), ("p03_b_small", EDGE / "p03_b_small.toml"),
                             ("p12_random1", EDGE / "p12_random1.toml"))
        for depth, flags in (("quick", ["--quick"]), ("default", []))]


def record(out: Path) -> int:
    """Run every golden run of this checkout into ``out`` (``<name>-<depth>.json`` and its log)."""
    out.mkdir(parents=True, exist_ok=True)
    for name, params, depth, flags in RUNS:
        t0 = time.perf_counter()
        cmd = [sys.executable, "-m", "verify", *flags, "--no-pdf", "--no-cache", "--json", str(out / f"{name}-{depth}.json"),
               "--figures", str(out / f"figures-{name}-{depth}")] + (["--params", str(params)] if params else [])
        with open(out / f"{name}-{depth}.log", "w") as log:
            rc = subprocess.run(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT).returncode
        print(f"{name} {depth}: exit {rc}, {time.perf_counter() - t0:.0f} s", flush=True)
    return 0


def compare(before: Path, after: Path, ignore: list[str], renames: Path | None) -> int:
    """Compare every golden run of ``before`` with the same run of ``after``; 1 when any differs."""
    sys.path.insert(0, str(ROOT))
    from verify.core.compare import compare_results
    pairs = tuple(tuple(line.split()[:2]) for line in renames.read_text().splitlines()
                  if line.strip() and not line.startswith("#")) if renames else ()
    bad = 0
    for name, _, depth, _ in RUNS:
        a, b = before / f"{name}-{depth}.json", after / f"{name}-{depth}.json"
        if not (a.is_file() and b.is_file()):
            print(f"{name} {depth}: missing ({a if not a.is_file() else b})")
            bad += 1
            continue
        diffs = compare_results(json.loads(a.read_text()), json.loads(b.read_text()), tuple(ignore), renames=pairs)
        print(f"{name} {depth}: {len(diffs)} difference(s)")
        for d in diffs[:20]:
            print("   ", d)
        bad += bool(diffs)
    return 1 if bad else 0


def main(argv: list[str] | None = None) -> int:
    """The command line (see the module's docstring)."""
    ap = argparse.ArgumentParser(prog="python tests/golden/golden.py", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record")
    r.add_argument("out", type=Path)
    c = sub.add_parser("compare")
    c.add_argument("before", type=Path)
    c.add_argument("after", type=Path)
    c.add_argument("--ignore", nargs="*", default=[])
    c.add_argument("--renames", type=Path)
    args = ap.parse_args(argv)
    if args.cmd == "record":
        return record(args.out)
    return compare(args.before, args.after, args.ignore, args.renames)


if __name__ == "__main__":
    sys.exit(main())
