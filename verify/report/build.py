"""Build the PDF: render the ``.tex`` and run latexmk on it, reporting what went wrong.

:func:`build_report` is the whole stage (``results.json`` -> ``.tex`` -> PDF);
:func:`build_pdf` runs latexmk on a ``.tex`` alone. Both return a
:class:`BuildResult`, never raise for a LaTeX failure, and kill latexmk and
pdflatex together on a timeout.
"""
from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

from verify.core.io import MIN_FONT_KEYWORD
from verify.core.results import load_results
from verify.report import tex as _tex
from verify.report.atlas import ATLAS_FILES, latest_atlas, load_atlas
from verify.report.robustness import FAULTS_FILE, load_faults
from verify.report.render import render_tex

__all__ = ["BuildResult", "build_pdf", "build_report", "figure_fonts"]


@dataclass(frozen=True)
class BuildResult:
    """The outcome of a PDF build.

    Attributes
    ----------
    pdf : Path or None
        The PDF next to the ``.tex``, or None if none was built.
    ok : bool
        True if the build succeeded without undefined references (or, from
        :func:`build_report`, if TeX is unavailable and only the ``.tex`` was
        written).
    message : str
        What happened, for a person; on failure the LaTeX error and the log's path.
    warnings : list of str
        The undefined-reference warnings of the final LaTeX run.
    """

    pdf: Path | None
    ok: bool
    message: str
    warnings: list[str] = field(default_factory=list)


_UNDEFINED = re.compile(
    r"(LaTeX Warning: (?:Reference|Citation) `[^']*' on page \S+ undefined[^\n]*"
    r"|Package hyperref Warning: (?:Hyper )?[Rr]eference `[^']*' on page \S+ undefined[^\n]*"
    r"|LaTeX Warning: There were undefined references\.?"
    r"|[^\n]*undefined references[^\n]*)")


def _unwrap_log(text: str) -> str:
    """Undo TeX's hard wrapping of log lines at ``max_print_line`` (79) characters."""
    lines, cur = [], ""
    for line in text.splitlines():
        cur += line
        if len(line) != 79:
            lines.append(cur)
            cur = ""
    if cur:
        lines.append(cur)
    return "\n".join(lines)


def _log_warnings(log: str) -> list[str]:
    """Undefined reference and citation warnings, once each, in order."""
    found = [m.group(0).strip() for m in _UNDEFINED.finditer(_unwrap_log(log))]
    return list(dict.fromkeys(found))


def _log_error(log: str) -> str:
    """The first TeX error of a log (``! ...`` and the two lines after it), or ""."""
    lines = _unwrap_log(log).splitlines()
    for i, line in enumerate(lines):
        if line.startswith("! ") or re.match(r"^\S+:\d+: ", line):
            return " | ".join(x.strip() for x in lines[i:i + 3] if x.strip())
    return ""


def _run(cmd: list[str], cwd: Path, timeout: float) -> tuple[int | None, str]:
    """Run a command in its own process group; on timeout kill the whole group (latexmk and pdflatex)."""
    env = dict(os.environ, max_print_line="10000", error_line="254", half_error_line="238")
    with subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          stdin=subprocess.DEVNULL, text=True, errors="replace", env=env,
                          start_new_session=True) as proc:
        try:
            out, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                proc.kill()
            out, _ = proc.communicate()
            return None, out
    return proc.returncode, out


def figure_fonts(log: str, tex_dir: Path) -> list[tuple[str, float]]:
    """Each included figure's smallest font size at print size (pt), from a LaTeX log and the figures' PDFs.

    The template's ``\\reportfigure`` writes each figure's printed width to the log; the figure's PDF holds its drawn
    width (its MediaBox) and its smallest font size at that width (the keyword that
    :func:`verify.core.io.save_figure` writes), so the printed size is their product with the scale.

    Parameters
    ----------
    log : str
        The LaTeX log of the report.
    tex_dir : Path
        The directory the report's figure paths are relative to (the ``.tex`` file's).

    Returns
    -------
    list of (str, float)
        ``(figure path, smallest font in pt at print size)``, in the order included; a figure without the keyword
        (drawn by another tool) or not found is left out.
    """
    out = []
    for path, shown in re.findall(r"^reportfigure: (.+?) shown width ([\d.]+)pt", _unwrap_log(log), flags=re.M):
        pdf = (Path(tex_dir) / path.strip())
        try:
            head = pdf.read_bytes()
        except OSError:
            continue
        box = re.search(rb"/MediaBox \[ *[\d.]+ +[\d.]+ +([\d.]+) +[\d.]+ *\]", head)
        font = re.search(rb"/Keywords \(" + MIN_FONT_KEYWORD.encode() + rb"=([\d.eE+-]+)\)", head)
        if box and font:
            out.append((path.strip(), float(font.group(1)) * float(shown) / float(box.group(1))))
    return out


def build_pdf(tex_path: Path, timeout: float = 300) -> BuildResult:
    """Compile a .tex file with latexmk in a build directory and copy the PDF next to it.

    Runs ``latexmk -pdf -interaction=nonstopmode -halt-on-error`` with the
    output directory ``build/`` beside the ``.tex`` (``reports/build/`` for the
    report), from the ``.tex``'s directory so relative figure paths resolve.
    If the first attempt fails, the auxiliary files are removed and it is
    tried once more (stale ``.aux`` files from an older template are a common
    cause).

    Parameters
    ----------
    tex_path : Path
        The LaTeX source.
    timeout : float, optional
        Seconds for each latexmk attempt; the process group is killed after it.

    Returns
    -------
    BuildResult
        ``ok`` is False if latexmk fails or times out, or if the final LaTeX run
        reports undefined references or citations (listed in ``warnings``).
    """
    tex_path = Path(tex_path).resolve()
    build_dir = tex_path.parent / "build"
    build_dir.mkdir(parents=True, exist_ok=True)
    if shutil.which("latexmk") is None:
        return BuildResult(None, False, f"latexmk not found; {_tex.install_hint()}", [])
    cmd = ["latexmk", "-pdf", "-interaction=nonstopmode", "-halt-on-error", "-file-line-error",
           f"-outdir={build_dir}", tex_path.name]
    log_path = build_dir / (tex_path.stem + ".log")
    built = build_dir / (tex_path.stem + ".pdf")
    for attempt in (1, 2):
        rc, output = _run(cmd, tex_path.parent, timeout)
        if rc == 0:
            break
        if rc is None:
            return BuildResult(None, False, f"latexmk timed out after {timeout:g} s; log: {log_path}", [])
        if attempt == 1:
            for ext in (".aux", ".toc", ".out", ".fdb_latexmk", ".fls", ".lof", ".lot"):
                (build_dir / (tex_path.stem + ext)).unlink(missing_ok=True)
    log = log_path.read_text(encoding="latin-1") if log_path.exists() else ""
    warnings = _log_warnings(log)
    if rc != 0:
        error = _log_error(log) or (output.strip().splitlines() or ["no output"])[-1]
        return BuildResult(None, False, f"latexmk failed (exit {rc}): {error}; log: {log_path}", warnings)
    if not built.exists():
        return BuildResult(None, False, f"latexmk succeeded but {built} is missing; log: {log_path}", warnings)
    pdf = tex_path.with_suffix(".pdf")
    shutil.copy2(built, pdf)
    pages = re.search(r"Output written on .*?\((\d+) pages?", log.replace("\n", ""))
    overfull = len(re.findall(r"^Overfull \\[hv]box", log, flags=re.M))
    info = f"wrote {pdf}" + (f" ({pages.group(1)} pages)" if pages else "")
    if overfull:
        info += f"; {overfull} overfull {'box' if overfull == 1 else 'boxes'}"
    fonts = figure_fonts(log, tex_path.parent)
    if fonts:
        name, size = min(fonts, key=lambda f: f[1])
        info += f"; smallest figure text {size:.1f} pt ({Path(name).name})"
    if warnings:
        return BuildResult(pdf, False, f"{info}; undefined references: {len(warnings)} (see {log_path})", warnings)
    return BuildResult(pdf, True, info, [])


def build_report(results_path: Path, figure_dir: Path, out_tex: Path, pdf: bool = True,
                 auto_install_tex: bool = False, atlas_path: Path | None = None) -> BuildResult:
    """Read results.json, render the .tex and, if asked, build the PDF.

    Parameters
    ----------
    results_path : Path
        The ``results.json`` written by the runner.
    figure_dir : Path
        The directory the claims' figure paths are relative to.
    out_tex : Path
        Where to write the LaTeX source (the PDF goes beside it).
    pdf : bool, optional
        Build the PDF too (default). If False only the ``.tex`` is written.
    auto_install_tex : bool, optional
        Install TeX with apt-get when it is missing and we are root (see
        :func:`verify.report.tex.ensure_tex`).
    atlas_path : Path, optional
        The claim atlas to show (default: the latest finished of ``atlas.json`` and ``atlas-coarse.json`` beside
        ``results_path``, if there is one).

    Returns
    -------
    BuildResult
        The result of :func:`build_pdf`; or, when only the ``.tex`` was written
        (``pdf=False``, or TeX is missing and cannot be installed), ``ok=True``,
        ``pdf=None`` and a message that, when TeX is missing, contains the one
        command that installs it.

    Raises
    ------
    ValueError
        If the document's ``schema`` is not 1, or it does not follow the schema
        (:class:`~verify.core.RecordError`, naming the field; missing fields are filled in).
    OSError
        If ``results_path`` cannot be read.
    """
    results = load_results(results_path, partial=True)
    atlas = (load_atlas(Path(atlas_path)) if atlas_path else
             latest_atlas(Path(results_path).with_name(n) for n in ATLAS_FILES))
    tex_path = render_tex(results, Path(figure_dir), Path(out_tex), atlas=atlas,
                          faults=load_faults(Path(results_path).with_name(FAULTS_FILE)))
    if not pdf:
        return BuildResult(None, True, f"wrote {tex_path}", [])
    available, message = _tex.ensure_tex(auto_install_tex)
    if not available:
        return BuildResult(None, True, f"wrote {tex_path}; PDF not built: {message}", [])
    return build_pdf(tex_path)
