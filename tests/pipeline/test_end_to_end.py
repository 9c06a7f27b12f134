"""The whole pipeline, quick: `python -m verify --quick` (the session's one run, ``conftest.quick_run``) writes a JSON
that parses and a PDF."""
import json
import shutil

import jsonschema
import pytest

from verify.core import ERRATUM_KINDS, RunRecord, Status
from verify.core.results import json_schema, load_results


#: the claims the catalogue expects proven, verified and refuted at the paper's parameters (quick depth), from the
#: registry: the run must find each as expected, every refutation with a rigorous witness
import verify.paper.claims  # noqa: E402,F401  (declares the claims)
from verify.core import REGISTRY  # noqa: E402

SYMBOLIC = [c.id for c in REGISTRY if c.expected_for("quick") is Status.CERTIFIED]
NUMERIC = [c.id for c in REGISTRY if c.expected_for("quick") is Status.VERIFIED]
REFUTED = [c.id for c in REGISTRY if c.expected_for("quick") is Status.REFUTED]
TEX = shutil.which("pdflatex") is not None and shutil.which("latexmk") is not None


@pytest.fixture(scope="module")
def run(quick_run):
    """The session's one quick pipeline (``conftest.quick_run``): ``(out, proc)``."""
    out, proc, _ = quick_run
    return out, proc


def test_exit_code_and_summary(run, catalogue_ids):
    out, proc = run
    assert proc["returncode"] == 0, proc["stdout"] + proc["stderr"]
    assert f"{len(catalogue_ids)} claims" in proc["stdout"]


def test_json_lists_every_catalogue_id(run, catalogue_ids):
    out, _ = run
    data = json.loads((out / "results.json").read_text())
    assert data["schema"] == 1
    jsonschema.validate(data, json_schema())       # the one schema of results.json (verify/core/results.schema.json)
    assert load_results(out / "results.json").claims.keys() == data["claims"].keys()   # and its typed loader
    assert sorted(data["claims"]) == sorted(catalogue_ids)
    record_fields = set(RunRecord.FIELDS)
    for cid, rec in data["claims"].items():
        assert rec["status"] in {str(s) for s in Status}
        assert rec["status"] == rec["expected"], cid
        assert isinstance(rec["seconds"], float)
        RunRecord.from_dict({k: v for k, v in rec.items() if k in record_fields})   # the run record's schema
        undeclared = [m["name"] for m in rec["methods"] if m["name"] not in rec["planned_methods"]]
        assert not undeclared, (cid, undeclared)   # every method a check reports is declared in the catalogue
    for cid in SYMBOLIC:
        assert data["claims"][cid]["status"] == "certified", cid
    for cid in REFUTED:
        assert data["claims"][cid]["status"] == "refuted", cid
        # issue 13: each refutation also rests on a counterexample enclosed in ball arithmetic, or (issue 28) on an
        # exact argument whose certificate the refuting method carries
        proven = {c["method"] for c in data["claims"][cid]["evidence"].get("certificates", ()) if c["verdict"] == "proven"}
        assert any(m["status"] == "refuted" and ("witness" in m["name"] or m["name"] in proven)
                   for m in data["claims"][cid]["methods"]), cid
    for cid in NUMERIC:
        assert data["claims"][cid]["status"] == "verified", cid
    assert sum(r["status"] == "certified" for r in data["claims"].values()) >= 22   # issue 13
    from verify.prover.record import KINDS, VERDICTS
    for cid, rec in data["claims"].items():     # every certificate in the one record shape, with its cost
        for c in rec["evidence"].get("certificates", ()):
            assert c["kind"] in KINDS and c["verdict"] in VERDICTS and c["boxes"] >= 0 and c["seconds"] >= 0, cid
    assert {"python", "packages", "git_commit"} <= set(data["environment"])
    kinds = {e["kind"] for e in data["errata"]}
    assert kinds <= set(ERRATUM_KINDS)
    false = {e["claim"] for e in data["errata"] if e["kind"] == "false"}
    assert false and false <= set(REFUTED)   # a false erratum names a refuted claim; each refuted one carries one:
    assert all(any(e["claim"] == cid and e["kind"] in ("false", "hypothesis") for e in data["errata"])
               for cid in REFUTED if data["claims"][cid].get("corrects") is None)
    assert all({"claim", "kind", "printed", "derived", "detail"} <= set(e) for e in data["errata"])
    assert data["run"]["rule_violations"] == []   # registry.ERRATUM_RULE across claims
    for cid, rec in data["claims"].items():       # every refuted claim has its corrected statement, decided
        if rec.get("corrects") is None and rec["status"] == "refuted":
            assert data["claims"][f"{cid}-corrected"]["status"] in ("certified", "verified"), cid


def test_figures_exist(run):
    out, _ = run
    data = json.loads((out / "results.json").read_text())
    figs = [f for rec in data["claims"].values() for f in rec["figures"]]
    assert figs
    for f in figs:
        assert (out / "figures" / f["file"]).stat().st_size > 1000
        assert (out / "figures" / f["file"]).with_suffix(".png").exists()
        assert f["caption"] and f["caption"] != f["file"]   # a caption that says what it shows


def test_tex_written(run, catalogue_ids):
    out, _ = run
    tex = (out / "proof-check.tex").read_text()
    for cid in catalogue_ids:
        assert cid in tex


@pytest.mark.skipif(not TEX, reason="pdflatex/latexmk not installed (.ci/run installs them)")
def test_pdf_built(run):
    out, proc = run
    pdf = out / "proof-check.pdf"
    assert pdf.exists(), proc["stdout"] + proc["stderr"]
    assert pdf.read_bytes()[:5] == b"%PDF-"
    assert pdf.stat().st_size > 20_000


@pytest.mark.skipif(not TEX, reason="pdflatex/latexmk not installed (.ci/run installs them)")
def test_report_stays_on_the_page(run):
    """The real report of the run (not a synthetic one): no box overfull by more than 10 pt, at most 60 pages, the
    main body at most 40, the consequence map legible, no figure text below 6 pt at print size, no note cut."""
    import re
    out, _ = run
    log = (out / "build" / "proof-check.log").read_text(errors="replace")
    wide = [float(w) for w in re.findall(r"^Overfull \\[hv]box \(([\d.]+)pt too \w+\)", log, flags=re.M) if float(w) > 10]
    assert not wide, wide
    pages = int(re.search(r"Output written on \S+ \((\d+) pages?", log).group(1))
    # issue 28: at most 60 pages in all, the main body (the title page to the errata) at most 40, the machine
    # evidence in the appendix (the appendix's first page number is the count of pages before it: the title page
    # has none)
    aux = (out / "build" / "proof-check.aux").read_text(errors="replace")
    appendix = int(re.search(r"\\newlabel\{sec:appendix\}\{\{[^}]*\}\{(\d+)\}", aux).group(1))
    assert pages <= 60 and appendix <= 40, (pages, appendix)
    # every drawing scaled to fit (the consequence map's parts) keeps its 7 pt labels at 6 pt or more
    natural = [float(w) for w in re.findall(r"^fitpicture: natural width ([\d.]+)pt", log, flags=re.M)]
    shown = [float(w) for w in re.findall(r"^fitpicture: shown width ([\d.]+)pt", log, flags=re.M)]
    assert natural and len(natural) == len(shown)
    assert min(7 * s / n for n, s in zip(natural, shown)) >= 6, list(zip(natural, shown))
    # every figure's smallest text at print size (its drawn size times the scale it is printed at) is 6 pt or more
    from verify.report.build import figure_fonts
    fonts = figure_fonts(log, out)
    assert len(fonts) == len(re.findall(r"^reportfigure: ", log, flags=re.M)) > 0
    assert min(f for _, f in fonts) >= 6, sorted(fonts, key=lambda f: f[1])[:3]
    # no note is cut: every check's text is printed whole
    tex = (out / "proof-check.tex").read_text()
    assert not re.search(r"\\ldots\{\} \{\\footnotesize\\emph\{\(\d+ characters", tex)


def test_the_findings_explain_every_refutation_once_and_show_their_evidence(quick_run):
    """At the paper's parameters every declared finding shows (issue 28): each refuted claim of the paper belongs to
    exactly one, and the run shows the evidence each declares (FINDING_RULE; the run's rule_violations are empty)."""
    from verify.core.findings import EVIDENCE
    from verify.core.registry import load_claims
    _, proc, data = quick_run
    states = {f["id"]: f for f in data["findings"]}
    assert list(states) == [f.id for f in load_claims().findings]
    refuted = [c for c, r in data["claims"].items() if r["status"] == "refuted" and not r.get("corrects")]
    assert refuted and all(sum(c in f["claims"] for f in states.values()) == 1 for c in refuted)
    assert all(f["active"] for f in states.values()), [i for i, f in states.items() if not f["active"]]
    assert all(EVIDENCE.index(f["evidence_shown"]) <= EVIDENCE.index(f["evidence"]) for f in states.values())


def test_the_printed_line_witnesses_reproduce_their_bounds(run):
    """Reproducible from the page (issue 28, item 6): each committed-line witness that Appendix II prints (exact state,
    direction and speed), read back from the generated text alone, gives the potential bound the page quotes, above
    the claimed value it refutes (the run's own reproducer, fed the printed fields instead of the record)."""
    import re
    from verify.paper.claims.reproduce import line_witness_reproduces
    from verify.paper.params import DEFAULTS as P
    out, _ = run
    tex = (out / "proof-check.tex").read_text()
    plain = tex.replace(r"\allowbreak{}", "").replace(r"\_", "_")
    items = re.findall(r"^\\item .*?\\texttt\{reply-bound-witness\}: (.*)$", plain, flags=re.M)
    assert len(items) >= 3, items       # universal-surface, partition-ocp, proposition-1 at least
    for item in items:
        printed = dict(re.findall(r"\\texttt\{(\w+)\} = ([^,;]+?)(?=[,;.]\s|\.$|;|,)", item))
        record = {"witness": {k: printed[k] for k in ("x", "y", "u_x", "u_y", "speed")},
                  **{k: printed[k] for k in ("potential_bound_float", "claimed_value", "t_max")}}
        assert line_witness_reproduces(record, P) is None, item
