"""The command line: ``python -m verify [--only ID ...] [--quick | --thorough] [--params FILE] ...``.

``python -m verify atlas [--grid 10x10] [--only ID ...] [--scheduler ADDRESS] ...`` maps the claims stated for
general parameters over ``(rho_v, rho_d)`` (:mod:`verify.paper.atlas`; ``python -m verify atlas --help``).

Exit codes
----------
0  every claim and every method ended as the registry expects (a claim skipped because its
   hypotheses fail for the given parameters counts as expected)
1  at least one claim or one of its methods deviates from its expected status (for example
   ``refuted`` or ``failed`` where ``certified`` was expected; a refuted claim whose confirming
   method stops confirming deviates too)
2  bad usage or invalid parameters (the message names the field and the allowed range)
3  at least one check crashed (status ``error``)
4  the claims are as expected but the report (its ``.tex``, its PDF or its site ``reports/site/``) failed to build
5  the results could not be written (the message names the file and the error; the table is still printed). It
   wins over 1, 3 and 4: the ``results.json`` on disk, if any, is not this run's, and no report is built from it
130  interrupted (Ctrl-C): the workers are ended and the previous ``results.json`` is left as it was
"""
from __future__ import annotations

import argparse
import contextlib
import fcntl
import multiprocessing
import os
import signal
import sys
import tempfile
import threading
from pathlib import Path

from verify.core.cache import DEFAULT_ROOT
from verify.core.engine import DaskEngine, EngineError, check_address
from verify.core.io import ROOT, write_json_atomic
from verify.core.procs import max_workers
import verify.paper.claims  # noqa: F401  (registers the checks)
from verify.paper.atlas import (COARSE, MAX_CELLS, AtlasError, AtlasGrid, atlas_claims, check_figure_dir, check_grid_size,
                                check_output_file, default_workers, draw_maps, run_atlas, write_atlas)
from verify.paper.params import DEFAULTS, GameParameters, ParameterError
from verify.core import REGISTRY, Status, UnknownClaimError
from verify.core.results import Results, load_results, typed_claims
from verify.core.runner import RunConfig, run_claims, unexpected
from verify.report import build_report
from verify.report.site import build_site

__all__ = ["main", "atlas_main", "build_parser", "build_atlas_parser", "EXIT_OK", "EXIT_DEVIATION", "EXIT_USAGE", "EXIT_ERROR",
           "EXIT_REPORT", "EXIT_WRITE", "EXIT_INTERRUPTED"]

EXIT_OK, EXIT_DEVIATION, EXIT_USAGE, EXIT_ERROR, EXIT_REPORT, EXIT_WRITE, EXIT_INTERRUPTED = 0, 1, 2, 3, 4, 5, 130
def _mark(status: str) -> str:
    """The table's mark of a status word (blank for a word that is not a status)."""
    return Status(status).mark if status in {str(s) for s in Status} else "  "


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (documented in ``README.md``)."""
    p = argparse.ArgumentParser(prog="python -m verify", description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog=__doc__[__doc__.index("Exit codes"):])
    p.add_argument("--only", nargs="+", metavar="ID", help="check only these claims (prints their verdicts; "
                   "writes JSON only with --json, never the PDF)")
    depth = p.add_mutually_exclusive_group()
    depth.add_argument("--quick", action="store_true", help="small sample counts (for tests and a first look)")
    depth.add_argument("--thorough", action="store_true",
                       help="larger sample counts (for example about 1000 states in partition-ocp); slower")
    # --params, --json and --figures stay text: Path("") is ".", and Path() drops a trailing "/"
    p.add_argument("--params", metavar="FILE", help="TOML parameter file (see README)")
    p.add_argument("--json", metavar="PATH", help="where to write results.json (default reports/results.json; a symlink "
                   "is followed: its target is written)")
    p.add_argument("--no-pdf", action="store_true", help="write the JSON and the .tex, skip the PDF")
    p.add_argument("--jobs", type=int, default=2, metavar="N", help="worker processes (default 2)")
    p.add_argument("--no-cache", action="store_true", help="ignore and do not write the result cache")
    p.add_argument("--install-tex", action="store_true",
                   help="if pdflatex is missing and we are root with apt-get, install TeX Live")
    p.add_argument("--list", action="store_true", help="list the claim ids and exit")
    p.add_argument("--figures", metavar="DIR", help="figure directory (default reports/figures)")
    return p


def _print_table(results: Results | dict, stream) -> None:
    claims = results.claims if isinstance(results, Results) else typed_claims(results["claims"])
    for cid, rec in claims.items():
        flag = ""
        status = str(rec.status)
        if rec.deviates():
            parts = [f"expected {rec.expected}"] if status != str(rec.expected) else []
            parts += [f"{n} {st} (expected {e})" for n, st, e in rec.method_deviations()]
            flag = "   <-- " + "; ".join(parts)
        cached = " (cached)" if rec.cached else ""
        seconds = 0 if rec.seconds is None else rec.seconds
        print(f"  [{_mark(status)}] {cid:22s} {status:10s} {seconds:7.2f}s{cached}{flag}", file=stream)


def _writable(path: Path) -> bool:
    """Whether ``path`` can be written atomically: its directory exists (or can be made) and takes a new file."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        if path.is_dir():
            return False
        with tempfile.NamedTemporaryFile(dir=path.parent, prefix=".probe-", delete=True):
            pass
        return True   # the atomic write replaces the file from a temporary beside it: the directory is what matters
    except OSError:
        return False


def _json_lock(path: Path):
    """An exclusive lock on ``path``'s lock file for the whole run (two runs to one ``results.json`` would silently
    lose one run's results): the open file holding it, or ``False`` if another run holds it."""
    fh = open(path.with_name(path.name + ".lock"), "w")
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        fh.close()
        return False
    return fh


def _why(exc: OSError) -> str:
    """An OS error in a few words: its reason and the file it is about (``File exists: reports``)."""
    return f"{exc.strerror}: {exc.filename}" if exc.strerror and exc.filename else exc.strerror or str(exc)


class _UsageError(Exception):
    """A bad option found before the run; the message names the option."""


def _output_file(option: str, text: str | Path) -> Path:
    """The regular file ``text`` names for ``option``, checked before the run: not a directory (nor a name ending in
    ``/``), not a FIFO or a device, in a directory that takes a new file. A symlink is followed: the file returned
    (written and locked) is its target, so a link to another run's file meets that run's lock.

    Raises
    ------
    _UsageError
        With the reason, naming ``option``.
    """
    text = os.fspath(text)
    if not text:
        raise _UsageError(f"{option}: an empty path; give a file, for example reports/results.json")
    if text.endswith(("/", os.sep)):
        raise _UsageError(f"{option}: {text} names a directory (it ends in '/'); give a file, for example "
                          f"{os.path.join(text, 'results.json')}")
    path = Path(os.path.realpath(text))
    if path.is_dir():
        raise _UsageError(f"{option}: {text} is a directory; give a file, for example {os.path.join(text, 'results.json')}")
    if path.exists() and not path.is_file():
        raise _UsageError(f"{option}: {text} is not a regular file (a FIFO, a device or a socket)")
    if not _writable(path):
        raise _UsageError(f"{option}: cannot write {text} (the directory is missing or not writable)")
    return path


def _output_dir(option: str, path: str | Path) -> Path:
    """The directory ``path`` for ``option``, created if missing and probed with a file, before the run.

    Raises
    ------
    _UsageError
        With the reason, naming ``option``.
    """
    if not os.fspath(path):
        raise _UsageError(f"{option}: an empty path; give a directory, for example reports/figures")
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise _UsageError(f"{option}: {path} exists and is not a directory")
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".probe-", delete=True):
            pass
    except OSError as exc:
        raise _UsageError(f"{option}: cannot write into {path} ({_why(exc)})") from None
    return path


@contextlib.contextmanager
def _interrupt_ends_the_workers():
    """While the run lasts, Ctrl-C (SIGINT) ends this process's worker processes before it raises
    :class:`KeyboardInterrupt` here: left alone, a busy worker would finish its claim first (the pool waits for it)
    and an idle one would print a traceback. A forked worker inherits the handler and ignores the signal: its parent
    ends it. Outside the main thread (where no handler can be set) nothing changes."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    owner = os.getpid()

    def on_sigint(signum, frame):
        if os.getpid() != owner:
            return
        for child in multiprocessing.active_children():
            child.terminate()
        raise KeyboardInterrupt
    previous = signal.signal(signal.SIGINT, on_sigint)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def build_atlas_parser() -> argparse.ArgumentParser:
    """The parser of ``python -m verify atlas`` (documented in ``README.md``)."""
    p = argparse.ArgumentParser(prog="python -m verify atlas",
                                description="Map each claim stated for general parameters over a (rho_v, rho_d) grid, "
                                "on dask.distributed; writes reports/atlas.json and one status map per claim. Exit 0 "
                                "when no cell ends in error, 3 otherwise, 2 on bad options.")
    p.add_argument("--grid", default="10x10", metavar="NVxND", help=f"cells along rho_v and rho_d (default 10x10, at "
                   f"most {MAX_CELLS} cells)")
    p.add_argument("--rho-v", nargs=2, type=float, default=(0.1, 0.9), metavar=("LO", "HI"),
                   help="the rho_v = Ve_max/Vp_max range, 0 < LO <= HI < 1 (default 0.1 0.9)")
    p.add_argument("--rho-d", nargs=2, type=float, default=(0.1, 1.0), metavar=("LO", "HI"),
                   help="the rho_d = b/l range, 0 < LO <= HI <= 1 (default 0.1 1.0)")
    p.add_argument("--ve-fraction", type=float, default=0.5, metavar="F", help="Ve = F Ve_max, 0 < F < 1 (default 0.5)")
    p.add_argument("--only", nargs="+", metavar="ID", help="map only these general claims (default: all but the heavy "
                   "value-hji, theorem-4, lemma-2, theorem-2)")
    p.add_argument("--depth", choices=("quick", "default", "thorough"), default="quick",
                   help="run depth of every task (default quick)")
    p.add_argument("--coarse", action="store_true", help="the coarse atlas of `make verify`: 5x5 cells of the cheap "
                   "claims (overrides --grid and --only)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="workers of the embedded LocalCluster (default: one per core)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="run on an existing Dask cluster (tcp://HOST:PORT)")
    p.add_argument("--connect-timeout", type=float, default=5.0, metavar="SECONDS",
                   help="how long to try reaching --scheduler before giving up (default 5)")
    # text, not Path: Path("out/") drops the slash, and Path("") is the current directory
    p.add_argument("--json", metavar="PATH", help="where to write atlas.json (default reports/atlas.json)")
    p.add_argument("--figures", metavar="DIR", help="where the maps go (default reports/figures)")
    p.add_argument("--no-cache", action="store_true", help="ignore and do not write the result cache")
    return p


def _grid_shape(text: str) -> tuple[int, int]:
    try:
        nv, nd = (int(t) for t in text.lower().split("x"))
    except ValueError:
        raise ValueError(f"--grid: expected NVxND with two positive integers (for example 10x10), got {text!r}") from None
    return nv, nd


def atlas_main(argv: list[str] | None = None) -> int:
    """``python -m verify atlas``: run the claim atlas; returns the exit code."""
    args = build_atlas_parser().parse_args(argv)
    # every option, every cell's game and both outputs are checked before a cluster starts: a refusal costs nothing
    try:
        nv, nd = (5, 5) if args.coarse else _grid_shape(args.grid)
        ids = atlas_claims(COARSE if args.coarse else args.only)
        check_grid_size(nv, nd, ids)   # with the estimate of these claims' cost
        grid = AtlasGrid.regular(nv, nd, tuple(args.rho_v), tuple(args.rho_d), args.ve_fraction)
        if args.workers is not None and args.scheduler is not None:
            raise AtlasError("--workers: sets the embedded cluster's size; an existing cluster (--scheduler) has its own")
        if not 0 < args.connect_timeout <= 600:
            raise AtlasError(f"--connect-timeout: must satisfy 0 < SECONDS <= 600, got {args.connect_timeout:g}")
        if args.workers is not None and not 1 <= args.workers <= max_workers():
            raise AtlasError(f"--workers: must satisfy 1 <= N <= {max_workers()} (4 x the cores), got {args.workers}")
        scheduler = None if args.scheduler is None else check_address(args.scheduler)   # "" is an error, not "local"
        json_path = check_output_file(ROOT / "reports" / "atlas.json" if args.json is None else args.json, "--json")
        figure_dir = check_figure_dir(ROOT / "reports" / "figures" if args.figures is None else args.figures)
        if json_path.resolve() == figure_dir.resolve() or json_path.resolve() in figure_dir.resolve().parents:
            raise AtlasError(f"--figures: {figure_dir} is --json's file {json_path} or under it; give them apart")
    except (AtlasError, EngineError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    try:
        engine = (DaskEngine.connect(scheduler, args.connect_timeout) if scheduler is not None
                  else DaskEngine.local(default_workers() if args.workers is None else args.workers))
    except EngineError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    with engine:
        atlas = run_atlas(grid, ids, engine, depth=args.depth,
                          cache_dir=None if args.no_cache else DEFAULT_ROOT, progress=sys.stderr.isatty())
    write_atlas(atlas, json_path)   # the results first: a map that fails to draw does not lose them
    atlas["figures"] = draw_maps(atlas, figure_dir)
    write_atlas(atlas, json_path)
    t = atlas["timing"]
    print(f"atlas: {t['cells']} cells x {len(ids)} claims = {t['tasks']} tasks on {atlas['engine']['workers']} "
          f"worker(s), {t['wall_seconds']:.1f}s ({t['cache_hits']} cached): "
          + ", ".join(f"{n} {k}" for k, n in atlas["counts"].items()))
    for cid, info in atlas["claims"].items():
        print(f"  {cid:28s} " + ", ".join(f"{n} {k}" for k, n in info["counts"].items()))
    print(f"atlas: {json_path}")
    return EXIT_ERROR if atlas["counts"].get("error") else EXIT_OK


def main(argv: list[str] | None = None) -> int:
    """Run the toolkit; returns the exit code (see the module docstring)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["atlas"]:
        return atlas_main(argv[1:])
    args = build_parser().parse_args(argv)
    if args.list:
        for claim in REGISTRY:
            print(f"{claim.id:22s} {claim.location:28s} {claim.title}")
        return EXIT_OK
    if args.params == "":
        print("error: --params: an empty path; give a TOML file, for example my_robot.toml", file=sys.stderr)
        return EXIT_USAGE
    try:
        params = GameParameters.from_toml(args.params) if args.params is not None else DEFAULTS
    except ParameterError as exc:
        print(f"error: --params: invalid parameters: {exc}", file=sys.stderr)
        return EXIT_USAGE
    max_jobs = max_workers()
    if not 1 <= args.jobs <= max_jobs:
        print(f"error: --jobs must satisfy 1 <= N <= {max_jobs} (4 x the cores), got {args.jobs}", file=sys.stderr)
        return EXIT_USAGE
    try:
        ids = tuple(dict.fromkeys(REGISTRY[i].id for i in args.only)) if args.only else None   # each id once
    except UnknownClaimError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    try:   # the outputs before the run, not after it
        shown = args.json if args.json is not None else None if ids else ROOT / "reports" / "results.json"
        json_path = _output_file("--json", shown) if shown is not None else None
        figure_dir = _output_dir("--figures", args.figures if args.figures is not None else ROOT / "reports" / "figures")
        try:
            lock = _json_lock(json_path) if json_path else None
        except OSError as exc:
            raise _UsageError(f"--json: cannot take the lock {json_path}.lock ({_why(exc)})") from None
    except _UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    if lock is False:
        print(f"error: --json: another run is writing {json_path}; wait for it or choose another path", file=sys.stderr)
        return EXIT_USAGE
    cfg = RunConfig(params=params, ids=ids, quick=args.quick, thorough=args.thorough, jobs=args.jobs,
                    cache_dir=None if args.no_cache else DEFAULT_ROOT, figure_dir=figure_dir,
                    progress=sys.stderr.isatty())
    try:
        with _interrupt_ends_the_workers():
            return _run_and_report(cfg, args, ids, json_path, shown, figure_dir)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        if lock:
            lock.close()


def _run_and_report(cfg: RunConfig, args: argparse.Namespace, ids: tuple[str, ...] | None, json_path: Path | None,
                    shown: str | Path | None, figure_dir: Path) -> int:
    """Run, write ``json_path`` (the resolved ``shown``), print the summary and the table, build the report of a full
    run; the exit code. A failure to write says so in one line and still prints the table."""
    doc = run_claims(cfg)
    written = False
    if json_path:
        try:
            write_json_atomic(json_path, doc)
            written = True
        except OSError as exc:
            print(f"error: --json: cannot write the results to {json_path} ({_why(exc)}); "
                  "the table below is all there is of this run", file=sys.stderr)
    # read back through the schema, as the report and the atlas read it
    results = load_results(json_path) if written else Results.from_dict(doc)
    counts: dict[str, int] = {}
    for rec in results.claims.values():
        counts[str(rec.status)] = counts.get(str(rec.status), 0) + 1
    print(f"{len(results.claims)} claims: " + ", ".join(f"{n} {k}" for k, n in sorted(counts.items()))
          + f"; {len(results.errata)} errata; {results.timing['total_seconds']:.1f}s "
          f"({results.timing['cache_hits']} cached)")
    _print_table(results, sys.stdout)
    if written:
        print(f"results: {shown}" + (f" -> {json_path}" if Path(shown).is_symlink() else ""))
    code = EXIT_OK
    if any(r.status == Status.ERROR for r in results.claims.values()):
        code = EXIT_ERROR
    elif deviations := unexpected(results):
        code = EXIT_DEVIATION
        print("deviations from the expected statuses: " + ", ".join(f"{c} ({s}, expected {e})" for c, s, e in deviations),
              file=sys.stderr)
    if json_path and not written:
        return EXIT_WRITE
    if ids is None and json_path:
        tex = json_path.parent / "proof-check.tex"
        try:
            res = build_report(json_path, figure_dir, tex, pdf=not args.no_pdf, auto_install_tex=args.install_tex)
        except OSError as exc:
            print(f"error: cannot write the report {tex} ({_why(exc)})", file=sys.stderr)
            return EXIT_REPORT if code == EXIT_OK else code
        print(res.message)
        if not res.ok and code == EXIT_OK:
            code = EXIT_REPORT
        # the site after the PDF, from the same results.json (which it only reads): its failure is a report failure
        site = build_site(json_path, figure_dir)
        print(site.message if site.ok else f"error: {site.message}", file=sys.stdout if site.ok else sys.stderr)
        if not site.ok and code == EXIT_OK:
            code = EXIT_REPORT
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
