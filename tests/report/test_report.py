"""Tests of the PDF report stage: escaping, the dependency graph, rendering, TeX handling, the build."""
from __future__ import annotations

import copy
import json
import os
import re
from pathlib import Path

import pytest

from verify.report import (TEX_PACKAGES, BuildResult, build_pdf, build_report, dependency_graph_tikz,
                           ensure_tex, render_tex, tex_available)
from verify.core import Status
from verify.report import build as rbuild
from verify.report import equations as requations
from verify.report import escape as rescape
from verify.report import evidence as revidence
from verify.report import graph as rgraph
from verify.report import records as rrecords
from verify.report import tex as rtex

needs_tex = pytest.mark.skipif(not tex_available(), reason="pdflatex/latexmk not installed")

SPECIALS = "_ % & # $ \\ { } ~ ^ < > |"
UNICODE = "ρ ≤ ∘ √ − ≥ θ ∈ é ²"


# ----- fixtures -----------------------------------------------------------------------------------
def _claim(status: str, expected: str, section: str, depends=(), **extra) -> dict:
    rec = {
        "status": status, "expected": expected, "title": f"A {status} claim", "location": "Lemma 1",
        "statement": "A statement.", "section": section, "depends": list(depends),
        "planned_methods": [], "pending": [], "expected_reason": "", "methods": [],
        "evidence": {}, "errata": [], "figures": [], "derivation": [], "seconds": 0.25, "cached": False,
    }
    rec.update(extra)
    return rec


@pytest.fixture(scope="module")
def figure_dir(tmp_path_factory) -> Path:
    """A figure directory holding one real figure as both PDF and PNG."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = tmp_path_factory.mktemp("figs")
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1, 2], [0, 1, 4])
    ax.set_title("rho_v vs t")
    for ext in ("pdf", "png"):
        fig.savefig(d / f"fig_ok.{ext}")
    fig.savefig(d / "odd#name.png")
    plt.close(fig)
    return d


@pytest.fixture()
def synthetic() -> dict:
    """A results document with every status, special characters, long evidence and every erratum kind."""
    long_matrix = (r"\left[\begin{matrix}" + " & ".join(rf"\sin{{\left(\theta_{{{i}}} + \psi \right)}}"
                                                        for i in range(8)) + r"\end{matrix}\right]")
    long_latex = " + ".join(rf"\frac{{x_{{{i}}}^{{2}}}}{{\sqrt{{1 + \rho_v^{{{i}}}}}}}" for i in range(30))
    errata_alpha = [
        {"claim": "alpha-1", "kind": "typo", "printed": "x_1 ≤ 100% & #2", "derived": "x_2 ≥ {a} ~ ^b",
         "detail": "Index off by one; nothing else changes. Path C:\\temp\\x."},
        {"claim": "alpha-1", "kind": "notation", "printed": "ρ used for two things", "derived": "ρ_v and ρ_d",
         "detail": "Notation <clash> | resolved.", "location": "Eq. (3) & Eq. (4)"},
    ]
    errata_gamma = [
        {"claim": "gamma", "kind": "hypothesis", "printed": "b < l", "derived": "b <= l suffices",
         "detail": "The proof needs only b <= l.", "printed_latex": r"b < l", "derived_latex": r"b \le l"},
        {"claim": "gamma", "kind": "false", "printed": "S = arcsin(ρ_v)", "derived": "S = arccos(ρ_v)",
         "detail": "Changes the usable part.", "printed_latex": r"S = \arcsin\left(\rho_{v}\right)",
         "derived_latex": long_latex},
    ]
    claims = {
        "alpha-1": _claim(
            "certified", "certified", "3 System model",
            title=f"Special characters {SPECIALS} and {UNICODE}",
            statement="For all x ∈ R: f∘g(x) ≤ √x − 1 holds with 100% certainty & more -- really.",
            location="Lemma 10, Eq. (A.2)",
            methods=[{"name": "sympy_identity", "status": "certified", "detail": "simplify(lhs - rhs) == 0 {exact}"},
                     {"name": "dense-sampling", "status": "verified", "detail": "10^6 samples, tol 1e-12 $"}],
            evidence={
                "samples": 1000000, "tolerance": 1e-12, "max_abs_residual": 3.141592653589793e-15,
                "domain": {"x": [-1.0, 1.0], "y_range": [0, 2]}, "exact": True, "nothing": None,
                "grid": [i * 0.001 for i in range(1000)],
                "points": [[i, i * 0.5] for i in range(50)],
                "labels": ["a_b", "c%d", "e&f"],
                "non_finite": ["inf", "-inf", "nan"],
                "key_with_{special}_chars%": "value with \\ and ~",
                "nested": {"level1": {"level2": {"level3": {"level4": {"level5": [1, 2, 3]}}}}},
                "table": [{"case": i, "ok": i % 2 == 0, "note": f"row {i} ρ"} for i in range(30)],
                "multi_line": "line one\nline two with a very long tail " + "x" * 150,
                "long_text": "word " * 400,
            },
            derivation=[{"label": "Short identity", "latex": r"\omega = \frac{u_{2} - u_{1}}{2 b}"},
                        {"label": "A very long expression (ρ_v ≤ 1)", "latex": long_latex},
                        {"label": "Unicode symbol from sympy", "latex": "ρ_{v} \\le 1"},
                        {"label": "A wide matrix", "latex": long_matrix}],
            figures=[{"file": f, "caption": "What " + f.split(".")[0].replace("_", " ") + " shows."} for f in ("fig_ok.png", "missing_fig.pdf", "odd#name.png")],
            errata=errata_alpha,
        ),
        "beta_2": _claim(
            "verified", "verified", "A Previous supporting results", ["alpha-1"],
            methods=[{"name": "dense-sampling", "status": "verified",
                      "detail": "n = 4096 samples on [0, 1]^2, tolerance 1e-9"}],
            evidence={"samples": 4096, "domain": "[0, 1]^2", "tolerance": 1e-9},
            pending=["interval-arithmetic (issue 7)"], cached=True,
        ),
        "gamma": _claim(
            "refuted", "refuted", "4 Motion strategies", ["beta_2", "alpha-1"],
            expected_reason="the printed angle is wrong",
            methods=[{"name": "counterexample", "status": "refuted", "detail": "x = 0.5 violates it"}],
            evidence={"counterexample": {"x": 0.5, "lhs": -0.25, "rhs": 0.125}}, errata=errata_gamma,
        ),
        "delta": _claim("failed", "verified", "4 Motion strategies", ["gamma"],
                        methods=[{"name": "bisection", "status": "failed", "detail": "did not converge"}]),
        "epsilon": _claim(
            "error", "certified", "4 Motion strategies", ["alpha-1"],
            error="ZeroDivisionError: division by zero in ρ_v ≤ 1 & 100%",
            traceback=("Traceback (most recent call last):\n  File \"verify/paper/claims/x.py\", line 3, in check\n"
                       "    return 1 / 0  # ρ ≤ 0 " + "y" * 200 + "\n\\end{Verbatim} sneaky\n"
                       "ZeroDivisionError: division by zero\n"),
            methods=[{"name": "check", "status": "error", "detail": "ZeroDivisionError: division by zero"}],
        ),
        "zeta": _claim("skipped", "certified", "5 The value of information", ["gamma"],
                       skip_reason="hypothesis fails: the barrier closes (rho_v >= tan(S)/rho_d)",
                       hypothesis_failed=True),
        "eta": _claim("skipped", "certified", "Odd section & 50% _name_", ["zeta", "not-in-this-run"],
                      skip_reason="not implemented", planned_methods=["sympy-derivation"]),
        "theta": _claim("skipped", "skipped", "A Previous supporting results", ["beta_2", "eta"],
                        expected_reason="not implemented (issue 6)", skip_reason="not implemented (issue 6)"),
    }
    return {
        "schema": 1,
        "paper": "Image Feedback based Optimal Control & the Value of Information #1",
        "parameters": {"l": 1.0, "b": 0.75, "Vp_max": 1.0, "Ve_max": 0.6, "Ve": 0.3, "q1": [0.8363, 0.6261],
                       "derived": {"rho_v": 0.6, "rho_d": 0.75, "S": 0.9272952180016123,
                                   "s_c": 0.42285392613294065, "y_c": 1.6666666666666667,
                                   "barrier_closes": False}},
        "run": {"quick": True, "jobs": 2, "only": None},
        "claims": claims,
        "errata": errata_alpha + errata_gamma,
        "environment": {"python": "3.11.7", "platform": "Linux-x86_64_test", "packages": {"sympy": "1.14.0"},
                        "git_commit": "0123456789abcdef-dirty", "cpu_count": 2},
        "timing": {"total_seconds": 1.5, "claim_seconds": 1.25, "cache_hits": 1, "claims_run": 7},
    }


@pytest.fixture(scope="module")
def catalogue() -> dict:
    """A results document for the real claim catalogue, every claim skipped (like a fresh run)."""
    import verify.paper.claims  # noqa: F401  (declares the catalogue)
    from verify.core import REGISTRY

    claims = {}
    for cid in REGISTRY.order():
        c = REGISTRY[cid]
        claims[cid] = {"status": "skipped", "expected": str(c.expected), **c.metadata(),
                       "methods": [{"name": m, "status": "skipped", "detail": "not implemented"} for m in c.methods],
                       "evidence": {}, "errata": [], "figures": [], "derivation": [],
                       "skip_reason": c.expected_reason or "not implemented", "seconds": 0.0, "cached": False}
    return {"schema": 1, "paper": "Image Feedback based Optimal Control and the Value of Information in a "
                                  "Differential Game",
            "parameters": {"l": 1.0, "derived": {"rho_v": 0.6}}, "run": {"quick": False, "jobs": 1, "only": None},
            "claims": claims, "errata": [],
            "environment": {"python": "3.11", "platform": "test", "packages": {}, "git_commit": None, "cpu_count": 1},
            "timing": {"total_seconds": 0.0, "claim_seconds": 0.0, "cache_hits": 0, "claims_run": len(claims)}}


# ----- escaping -------------------------------------------------------------------------------------
@pytest.mark.parametrize("char, escaped", [
    ("\\", r"\textbackslash{}"), ("&", r"\&"), ("%", r"\%"), ("$", r"\$"), ("#", r"\#"), ("_", r"\_"),
    ("{", r"\{"), ("}", r"\}"), ("~", r"\textasciitilde{}"), ("^", r"\textasciicircum{}"),
    ("<", r"\textless{}"), (">", r"\textgreater{}"), ("|", r"\textbar{}"),
])
def test_escape_each_special_character(char, escaped):
    assert rescape.latex_escape(f"a{char}b") == f"a{escaped}b"


@pytest.mark.parametrize("char, escaped", [
    ("ρ", r"\ensuremath{\rho}"), ("≤", r"\ensuremath{\le}"), ("∘", r"\ensuremath{\circ}"),
    ("√", r"\ensuremath{\surd}"), ("−", r"\ensuremath{-}"), ("é", "e"),
])
def test_escape_unicode(char, escaped):
    assert rescape.latex_escape(char) == escaped


def test_escape_output_is_ascii_and_dash_safe():
    out = rescape.latex_escape(SPECIALS + UNICODE + " ☃ a--b\nnext\tline")
    assert out.isascii()
    assert "--" not in out.replace(r"\ensuremath{-}", "")
    assert "\n" not in out and "\t" not in out
    assert "[U+2603]" in out
    assert rescape.latex_escape(None) == ""
    assert rescape.latex_escape(42) == "42"


def test_breakable_escape_allows_breaks_in_identifiers():
    assert rescape.latex_escape("a_b", breakable=True) == r"a\_\allowbreak{}b"
    assert rescape.latex_escape("x-y", breakable=True) == r"x-\allowbreak{}y"


def test_plain_text_is_ascii():
    assert rescape.plain_text("ρ ≤ 1 — done") == "rho <= 1 - done"
    assert rescape.plain_text("a\tb\r\nc").isascii()


def test_claim_label_is_safe_and_injective():
    assert rescape.claim_label("lemma-10") == "claim:lemma-10"
    assert rescape.claim_label("a_b") != rescape.claim_label("a b")
    assert re.fullmatch(r"claim:[A-Za-z0-9.+-]+", rescape.claim_label("weird {id}#ρ"))


def test_format_number():
    assert rescape.format_number(0.1234567891) == r"\ensuremath{0.123457}"
    assert rescape.format_number(-2.5e-12) == r"\ensuremath{-2.5\times 10^{-12}}"
    assert rescape.format_number(1e20) == r"\ensuremath{10^{20}}"
    assert rescape.format_number(7) == r"\ensuremath{7}"
    assert rescape.format_number(True) == r"\texttt{true}"
    assert rescape.format_number(None) == r"\emph{null}"
    assert rescape.format_number(float("inf")) == r"\ensuremath{\infty}"


def test_evidence_is_shortened_and_escaped():
    out = revidence.render_evidence({"grid_points": list(range(1000, 2000)), "x%": "a&b", "tuples": [[1, 2]] * 40,
                                  "items": [{"k": i} for i in range(50)]}, path="claims.c.evidence", budget=26)
    assert r"\item[{grid\_\allowbreak{}points}]" in out
    assert r"1000 values, min \ensuremath{1000}, max \ensuremath{1999}" in out
    assert r"\ensuremath{1005}" in out and "1006" not in out  # only the first few numbers are listed
    assert "40 entries" in out
    assert re.search(r"first \d+ of 50 rows", out)
    assert r"x\%" in out and r"a\&b" in out
    deep = revidence.render_evidence({"a": {"b": {"c": {"d": {"e": {"f": 1}}}}}}, path="e")
    assert deep.count(r"\begin{evidence}") == 4  # deeper levels are named by their shape and path
    assert "dict of 1 key (e)" in _unescape_path(deep) and "e.a.b.c.d" in _json_paths(deep)
    records = revidence.render_evidence([{"case": i, "ok": True} for i in range(25)])
    assert r"\begin{tabular}{@{}lll@{}}" in records and re.search(r"first \d+ of 25 rows", records)


def _unescape_path(tex: str) -> str:
    """A breakable-escaped JSON path back to text."""
    return tex.replace(r"\allowbreak{}", "").replace(r"\_", "_").replace("-{}", "-")


def _json_paths(tex: str) -> set[str]:
    """The results.json paths a rendering names."""
    return {_unescape_path(p) for p in re.findall(r"results\.json, \\texttt\{((?:[^{}]|\{\})*)\}", tex)}


def test_long_list_is_summarised_with_its_count_and_json_path():
    """A long list shows its first rows, says how many there are and where results.json keeps them all."""
    states = [{"stratum": "I" if i % 2 else "II", "x": i * 0.1, "y": -i * 0.2, "agree": i % 3 == 0} for i in range(309)]
    out = revidence.render_evidence({"states": states, "n": 309}, path="claims.partition-ocp.evidence")
    assert re.search(r"first \d+ of 309 rows", out)
    assert "claims.partition-ocp.evidence.states" in _json_paths(out)
    assert out.count(r"\\") < 20   # a few rows, not 309
    # a list of numbers and a long verbatim text too
    out = revidence.render_evidence({"grid": list(range(5000)), "log": "\n".join(f"line {i}" for i in range(200))},
                                    path="claims.x.evidence")
    assert "5000 values" in out and "first 14 of 200 lines" in out
    assert {"claims.x.evidence.grid", "claims.x.evidence.log"} <= _json_paths(out)
    # keys that are not identifiers are quoted in the path
    assert revidence.json_path("claims.v.evidence", "V=0.3") == 'claims.v.evidence["V=0.3"]'


def test_evidence_is_at_most_about_a_page():
    """However much a check records, its evidence is cut to about a page; every entry is still named."""
    big = {f"block_{k}": {"rows": [{"a": i, "b": i * 0.5, "c": "text " * 3, "d": [i, i + 1]} for i in range(400)],
                          "by": {f"s{j}": {"n": j, "ok": j} for j in range(20)}} for k in range(12)}
    out = revidence.render_evidence(big, path="claims.big.evidence")
    assert out.count(r"\\") + out.count(r"\item") < 120
    for k in range(12):
        assert f"block\\_\\allowbreak{{}}{k}" in out


def test_no_truncated_json_in_evidence():
    """Nested evidence is shown as tables or key: value lines, or named by its shape: never as a cut JSON text."""
    cert = {"verdict": True, "domain": {"r": ["0", "10"], "xi": ["1", "1"], "z0": ["-5/2", "-11/100"]}, "boxes": 19,
            "options": {"derivative": True, "monotone": True, "split": "influence"}, "witness": None,
            "reason": "f > 0 on every box of the tiling"}
    ev = {"arb": {"certificates": {f"case {i}": {"lemma": {"deep": cert}} for i in range(6)}}}
    out = revidence.render_evidence(ev, path="claims.lemma-3.evidence", budget=26)
    assert '": ' not in out and '{"' not in out and '", "' not in out  # no JSON text at all
    assert " ..." not in out
    assert 'claims.lemma-3.evidence.arb.certificates["case 0"].lemma' in _json_paths(out)
    s = revidence.compact({"a": list(range(1000))}, limit=50)
    assert "..." not in s and "dict of 1 key" in s
    assert revidence.format_value({"x": [1, 2], "y": {"z": "w"}}) == (r"x: (\ensuremath{1}, \ensuremath{2}); "
                                                                       r"y: (z: w)")


def test_derivation_label_typesets_math():
    assert rescape.derivation_label("area $x^2$ of a_b") == r"area \ensuremath{x^2} of a\_b"
    assert rescape.derivation_label(r"\dot x \;(\omega,\nu)") == r"\ensuremath{\dot x \;(\omega,\nu)}"
    assert rescape.derivation_label("Short identity") == "Short identity"
    assert rescape.derivation_label("unpaired $ dollar") == r"unpaired \$ dollar"
    assert rescape.derivation_label("bad $x^{2$ brace") == r"bad \$x\textasciicircum{}\{2\$ brace"


@pytest.mark.parametrize("text, shown, kept", [
    ("outside (0, phi_TS) and F_phi < 0 on [0, r_TS(phi))",
     [r"\ensuremath{\phi_{TS}}", r"\ensuremath{F_{\phi}}", r"\ensuremath{r_{TS}}", r"\ensuremath{\phi}"], []),
    ("p = b^2/(2a), d/sqrt(d^2+4p^2), rho_v^4 rho_d^2 < 1",
     [r"\ensuremath{b^2}", r"\ensuremath{d^2}", r"4\ensuremath{p^2}", r"\ensuremath{\rho_v^4}", r"\ensuremath{\rho_d^2}"], []),
    ("r_bar_1, tau_s, t_max, Gamma_P(Ve_max), eps",
     [r"\ensuremath{\bar{r}_{1}}", r"\ensuremath{\tau_{s}}", r"\ensuremath{t_{\max}}", r"\ensuremath{\Gamma_{P(V_e^{\max})}}",
      r"\ensuremath{\varepsilon}"], []),
    ("see verify/paper/certify/reply_values.py, run.rule_violations and negative_controls; 1e-9, x = 3, a $ sign",
     [r"\texttt{negative\_\allowbreak{}controls}"], [r"reply\_\allowbreak{}values", r"rule\_\allowbreak{}violations", "1e-", r"\$"]),
])
def test_prose_typesets_plain_text_symbols_and_leaves_paths_alone(text, shown, kept):
    """Issue 28: no raw ASCII identifiers in prose. Symbols become math, code identifiers typewriter; paths, JSON
    paths, numbers and a stray dollar stay text; the result is pure ASCII LaTeX."""
    tex = rescape.prose_text(text)
    for piece in shown + kept:
        assert piece in tex, (piece, tex)
    for piece in kept:
        assert r"\ensuremath{" + piece not in tex and r"\texttt{" + piece not in tex
    assert tex.isascii()
    assert rescape.prose_text(None) == ""


def test_figure_fonts_at_print_size(tmp_path):
    """A figure's smallest text at print size is its drawn size times the printed scale (issue 28): save_figure
    records the drawn size in the PDF, the report's log the printed width."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from verify.core.io import save_figure
    from verify.report.build import figure_fonts
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot([0, 1], [0, 1])
    ax.tick_params(labelsize=9)
    ax.text(0.5, 0.5, "small", fontsize=5)
    name = save_figure(fig, tmp_path / "figures", "f")
    width = float(re.search(rb"/MediaBox \[ *[\d.]+ +[\d.]+ +([\d.]+)", (tmp_path / "figures" / name).read_bytes()).group(1))
    log = f"reportfigure: figures/{name} shown width {width / 2:.5f}pt\nreportfigure: figures/missing.pdf shown width 1pt\n"
    assert figure_fonts(log, tmp_path) == [(f"figures/{name}", pytest.approx(2.5))]   # the 5 pt text at half size


def test_caption_typesets_the_papers_symbols():
    tex = rescape.caption_text("Time Pi_P(Ve) saves over Pi_P(Ve_max) on R_S' - R_S; rho_v = 0.6; $x^2$; file_name")
    assert r"\ensuremath{\Pi_{P(V_e)}}" in tex and r"\ensuremath{\Pi_{P(V_e^{\max})}}" in tex
    assert r"\ensuremath{R_S' - R_S}" in tex and r"\ensuremath{\rho_v}" in tex and r"\ensuremath{x^2}" in tex
    assert r"\texttt{file\_\allowbreak{}name}" in tex   # a code identifier, in typewriter
    assert rescape.caption_text("Vendor's Venn diagram") == "Vendor's Venn diagram"  # whole words only


def test_split_math_cuts_only_at_top_level():
    assert requations.split_math(r"a + b - c = d", width=2) == ["a", "+ b", "- c", "= d"]
    assert requations.split_math(r"a + b - c = d", width=4) == ["a + b", "- c = d"]
    assert requations.split_math(r"\left(a + b\right) \frac{c + d}{e}", width=3) is None
    assert requations.split_math(r"\begin{matrix}a + b\end{matrix}", width=3) is None
    assert requations.split_math(r"x \leftarrow y + z", width=3) == [r"x \leftarrow y", "+ z"]
    assert requations.split_math(r"\{a + b\} + [c", width=3) is None  # unbalanced: do not guess


# ----- dependency graph ------------------------------------------------------------------------------
def _parse_tikz(tikz: str) -> tuple[dict[str, str], set[tuple[str, str]]]:
    """Node names -> labels, and the set of (from label, to label) edges of a drawn graph."""
    nodes = dict(re.findall(r"\\node\[[^\]]*\] \((n\d+)\) at \([^)]*\) \{\\hyperref\[([^\]]+)\]", tikz))
    edges = set()
    for src, dst in re.findall(r"\\draw\[dep(?:, fromrefuted|, corrects)?\] \((n\d+)\)(?: -- \([^)]*\))*? -- \((n\d+)\);", tikz):
        edges.add((nodes[src], nodes[dst]))
    return nodes, edges


@pytest.mark.parametrize("doc", ["synthetic", "catalogue"])
def test_graph_nodes_edges_and_layers(doc, request):
    claims = request.getfixturevalue(doc)["claims"]
    tikz = dependency_graph_tikz(claims)
    assert tikz.startswith(r"\begin{tikzpicture}") and tikz.rstrip().endswith(r"\end{tikzpicture}")
    nodes, edges = _parse_tikz(tikz)
    labels = {rescape.claim_label(c): c for c in claims}
    assert sorted(nodes.values()) == sorted(labels)  # every claim exactly once
    expected_edges = {(rescape.claim_label(d), rescape.claim_label(c))
                      for c, r in claims.items() for d in [*r["depends"], *([r["corrects"]] if r.get("corrects") else [])]
                      if d in claims}   # a corrected statement hangs below the claim it corrects
    assert edges == expected_edges
    layout = rgraph.layout_graph(claims)
    for c, r in claims.items():
        for d in r["depends"]:
            if d in claims:
                assert layout.layer_of[d] < layout.layer_of[c], (d, c)
    assert sorted(c for layer in layout.layers for c in layer) == sorted(claims)
    # Boxes of a layer do not overlap.
    for layer in layout.layers:
        xs = [layout.x[c] for c in layer]
        assert xs == sorted(xs)


def test_graph_parts_split_the_map_into_whole_sections_that_fit_the_page(catalogue):
    """The consequence map in parts (issue 28): every claim is drawn in full in exactly one part, a corrected
    statement with the claim it corrects; every arrow of the whole map is drawn in some part (from a ghost box when
    its tail lies in another part); and each part is narrow enough for 6 pt labels on a 17 cm line."""
    claims = catalogue["claims"]
    parts = rgraph.graph_parts(claims)
    assert len(parts) > 1 and sorted(c for p in parts for c in p) == sorted(claims)
    part_of = {c: k for k, p in enumerate(parts) for c in p}
    for c, r in claims.items():
        if r.get("corrects") in claims:
            assert part_of[c] == part_of[r["corrects"]]
    drawn = set()
    for p in parts:
        tikz = rgraph.dependency_graph_tikz(claims, part=p)
        nodes, edges = _parse_tikz(tikz)
        full = {n for n, lab in nodes.items() if lab in {rescape.claim_label(c) for c in p}}
        assert len(full) == len(p)
        assert tikz.count("claim, ghost") == len(nodes) - len(p)   # the others are ghosts
        assert all(dst in {rescape.claim_label(c) for c in p} for _, dst in edges)   # arrows end in the part
        drawn |= edges
        assert rgraph.graph_width(claims, p) * 6 / 7 <= 17.0
    _, whole = _parse_tikz(dependency_graph_tikz(claims))
    assert drawn == whole
    # a ghost sits just above its first user, not in the top layer
    d, ghosts = rgraph._part_claims(rgraph.typed_claims(claims), parts[-1])
    layout = rgraph.layout_graph(d, sink=ghosts)
    for g in ghosts:
        users = [layout.layer_of[v] for u, v in layout.edges if u == g]
        assert layout.layer_of[g] == min(users) - 1


def test_graph_layering_is_longest_path():
    claims = {"a": {"depends": []}, "b": {"depends": ["a"]}, "c": {"depends": ["b"]}, "d": {"depends": ["a", "c"]}}
    layout = rgraph.layout_graph(claims)
    assert layout.layer_of == {"a": 0, "b": 1, "c": 2, "d": 3}
    assert len(layout.routes[("a", "d")]) == 2  # a long edge passes two dummy points
    assert layout.crossings == 0


def test_graph_cycle_raises():
    with pytest.raises(ValueError, match="cycle"):
        rgraph.layout_graph({"a": {"depends": ["c"]}, "b": {"depends": ["a"]}, "c": {"depends": ["b"]}})
    with pytest.raises(ValueError, match="cycle"):
        dependency_graph_tikz({"a": {"depends": ["a"], "status": "skipped", "expected": "skipped"}})


def test_graph_marks_status_and_deviation(synthetic):
    tikz = dependency_graph_tikz(synthetic["claims"])
    assert "fill=stcertified" in tikz and "fill=sterror" in tikz
    line = next(l for l in tikz.splitlines() if "claim:delta" in l)
    assert "deviates" in line  # failed but expected verified
    line = next(l for l in tikz.splitlines() if "claim:zeta" in l)
    assert "deviates" not in line  # a failed hypothesis is not a deviation


def test_graph_crossing_reduction_untangles_a_swap():
    # Catalogue order puts the children in the opposite order of their parents.
    claims = {"p": {"depends": []}, "q": {"depends": []}, "y": {"depends": ["q"]}, "x": {"depends": ["p"]}}
    assert rgraph.layout_graph(claims).crossings == 0


# ----- statuses ----------------------------------------------------------------------------------------
def _luminance(hex_colour: str) -> float:
    """WCAG relative luminance of an HTML hex colour."""
    def channel(c: int) -> float:
        c = c / 255
        return c / 12.92 if c <= 0.03928 else ((c + 0.055) / 1.055) ** 2.4
    r, g, b = (int(hex_colour[i:i + 2], 16) for i in (0, 2, 4))
    return 0.2126 * channel(r) + 0.7152 * channel(g) + 0.0722 * channel(b)


@pytest.mark.parametrize("status", list(Status))
def test_status_carries_its_meaning_and_a_readable_colour(status):
    assert Status(status.value) is status and status == status.value and str(status) == status.value
    assert status.meaning.strip() and "\n" not in status.meaning
    assert re.fullmatch(r"[0-9A-F]{6}", status.colour)
    assert status.text_colour in ("white", "black")
    # the text colour is the more legible of the two on the fill (WCAG contrast ratio)
    fill = _luminance(status.colour)
    contrast = {"white": 1.05 / (fill + 0.05), "black": (fill + 0.05) / 0.05}
    assert contrast[status.text_colour] == max(contrast.values())


def test_statuses_have_distinct_colours():
    assert len({s.colour for s in Status}) == len(Status)


def test_status_key_maps_unknown_words_to_unknown():
    assert [rrecords.status_key(s) for s in Status] == [s.value for s in Status]
    assert rrecords.status_key("verified") == "verified"
    for odd in ("mystery", None, 3, ["verified"], {"a": 1}):  # unhashable values too: no exception
        assert rrecords.status_key(odd) == rrecords.UNKNOWN


def test_report_colours_and_legend_come_from_status(tmp_path):
    """The template defines each status's colours and states its meaning from Status alone."""
    tex = render_tex({"schema": 1, "claims": {}}, tmp_path, tmp_path / "s.tex").read_text()
    for s in Status:
        assert rf"\definecolor{{st{s}}}{{HTML}}{{{s.colour}}}" in tex
        assert rf"\colorlet{{sttext{s}}}{{{s.text_colour}}}" in tex
        assert rf"\statusbox{{{s}}}{{{s}}} & {rescape.latex_escape(s.meaning)} \\" in tex
    # a status of a newer schema still has colours
    assert r"\definecolor{stunknown}" in tex and r"\colorlet{sttextunknown}" in tex


def test_graph_colours_every_status_the_template_defines(tmp_path):
    claims = {s.value: {"status": s.value, "expected": s.value, "depends": []} for s in Status}
    claims["odd"] = {"status": "mystery", "expected": "mystery", "depends": []}
    tikz = dependency_graph_tikz(claims)
    tex = render_tex({"schema": 1, "claims": {}}, tmp_path, tmp_path / "g.tex").read_text()
    keys = set(re.findall(r"fill=st(\w+), text=sttext\1", tikz))
    assert keys == {s.value for s in Status} | {"unknown"}
    for key in keys:
        assert rf"\definecolor{{st{key}}}" in tex and rf"\colorlet{{sttext{key}}}" in tex


# ----- rendering -------------------------------------------------------------------------------------
def test_render_synthetic(synthetic, figure_dir, tmp_path):
    out = render_tex(synthetic, figure_dir, tmp_path / "out" / "proof-check.tex")
    assert out == tmp_path / "out" / "proof-check.tex"
    tex = out.read_text()
    assert tex.isascii()
    for cid in synthetic["claims"]:
        assert rf"\label{{{rescape.claim_label(cid)}}}" in tex
        assert rescape.latex_escape(cid) in tex
    assert r"\section{Errata}" in tex
    assert tex.count(r"\kindbox{false}") >= 3  # legend, errata section, the claim's errata
    for kind in ("typo", "notation", "hypothesis"):
        assert rf"\kindbox{{{kind}}}{{{kind}}}" in tex
    assert r"\fiteq{b \le l}" in tex  # printed/derived LaTeX in math mode
    rel = Path(os.path.relpath(figure_dir / "fig_ok.pdf", out.parent)).as_posix()
    assert rf"\reportfigure[width=\linewidth,height=0.36\textheight,keepaspectratio]{{{rel}}}" in tex
    assert "What fig ok shows." in tex   # the caption, not the file name
    assert r"A very long expression (\ensuremath{\rho}\_v \ensuremath{\le} 1):" in tex  # a text label stays text
    assert r"\texttt{missing\_\allowbreak{}fig.\allowbreak{}pdf} is missing from the figure directory" in tex
    assert r"\texttt{odd\#name.\allowbreak{}png} has a path that LaTeX cannot include" in tex
    # The long sum is broken into lines; the matrix cannot be, and is shrunk to fit instead.
    assert "\\begin{align*}\n" + r"&\fiteq[0.95\linewidth]{\frac{x_{0}^{2}}" in tex
    assert r"&\quad\fiteq[0.9\linewidth]{+ \frac{x_{" in tex
    assert r"\fiteq{\left[\begin{matrix}\sin{\left(\theta_{0} + \psi \right)}" in tex
    assert r"Short identity:\quad\fiteq[0.8\linewidth]{\omega = \frac{u_{2} - u_{1}}{2 b}}" in tex  # label and math, one line
    assert r"\begin{Verbatim}" in tex and r"\end {Verbatim} sneaky" in tex
    assert "DEVIATIONS: 3 of 8 claims not as expected" in tex  # delta, epsilon, eta; not zeta
    assert "Quick run" in tex
    assert r"\texttt{not-in-this-run}~(not in this run)" in tex
    # Sections follow the paper: numbered sections, then appendices, then anything else.
    order = [tex.index(s) for s in (r"\section{Paper Section 3", r"\section{Paper Section 4",
                                    r"\section{Paper Section 5", r"\section{Paper Appendix A",
                                    r"\section{\texorpdfstring{Odd section")]
    assert order == sorted(order)


def test_render_tolerates_minimal_documents(tmp_path):
    doc = {"schema": 1, "claims": {"x": {"status": "mystery", "expected": "certified", "depends": []}}}
    tex = render_tex(doc, tmp_path, tmp_path / "min.tex").read_text()
    assert r"\statusbox{unknown}{mystery}" in tex
    empty = render_tex({"schema": 1, "claims": {}}, tmp_path, tmp_path / "empty.tex").read_text()
    assert "No claim decided yet" in empty and "No errata were found." in empty


def test_verdict_when_everything_is_as_expected(synthetic, figure_dir, tmp_path):
    doc = copy.deepcopy(synthetic)
    for cid in ("delta", "epsilon", "eta"):
        doc["claims"][cid]["expected"] = doc["claims"][cid]["status"]
    doc["errata"] = doc["errata"][:1]
    tex = render_tex(doc, figure_dir, tmp_path / "p.tex").read_text()
    assert "Every status matched the catalogue's expectation (3 claims decided)" in tex
    assert ("2 not yet implemented; 1 skipped because their hypotheses fail; 1 undecided; 1 crashed; "
            "1 erratum") in tex
    assert "DEVIATIONS" not in tex
    assert r"Refuted:}} \hyperref[claim:gamma]" in tex


# ----- TeX detection and installation ------------------------------------------------------------------
def test_install_command():
    assert rtex.install_command(root=True) == (
        "apt-get install -y --no-install-recommends texlive-latex-base texlive-latex-recommended "
        "texlive-fonts-recommended texlive-pictures latexmk")
    assert rtex.install_command(root=False).startswith("sudo apt-get install -y --no-install-recommends ")
    assert TEX_PACKAGES[-1] == "latexmk"


@pytest.fixture()
def no_tex(monkeypatch):
    """Pretend pdflatex and latexmk are missing (apt-get is still found)."""
    real_which = rtex.shutil.which
    installed = {"done": False}

    def which(name, *a, **k):
        if name in ("pdflatex", "latexmk") and not installed["done"]:
            return None
        if name == "apt-get":
            return "/usr/bin/apt-get"
        return real_which(name, *a, **k)

    monkeypatch.setattr(rtex.shutil, "which", which)
    return installed


def test_ensure_tex_without_auto_install_gives_the_command(no_tex, monkeypatch):
    monkeypatch.setattr(rtex.os, "geteuid", lambda: 1000, raising=False)
    ok, msg = ensure_tex(auto_install=False)
    assert not ok and "sudo " + rtex.install_command(root=True) in msg
    ok, msg = ensure_tex(auto_install=True)  # not root: never installs
    assert not ok and "sudo apt-get install" in msg


def test_ensure_tex_installs_as_root_and_updates_only_after_a_failure(no_tex, monkeypatch):
    monkeypatch.setattr(rtex.os, "geteuid", lambda: 0, raising=False)
    calls = []

    def fake_stream(cmd, out):
        calls.append(cmd[:2])
        if cmd[1] == "install" and len(calls) == 1:
            return 100  # no package lists yet
        if cmd[1] == "install":
            no_tex["done"] = True
        return 0

    monkeypatch.setattr(rtex, "_stream", fake_stream)
    ok, msg = ensure_tex(auto_install=True)
    assert ok, msg
    assert calls == [["apt-get", "install"], ["apt-get", "update"], ["apt-get", "install"]]


def test_ensure_tex_reports_failed_installation(no_tex, monkeypatch):
    monkeypatch.setattr(rtex.os, "geteuid", lambda: 0, raising=False)
    monkeypatch.setattr(rtex, "_stream", lambda cmd, out: 1)
    ok, msg = ensure_tex(auto_install=True)
    assert not ok and "apt-get install -y --no-install-recommends" in msg and "sudo" not in msg


def test_build_report_without_tex_writes_tex_only(synthetic, figure_dir, tmp_path, no_tex, monkeypatch):
    monkeypatch.setattr(rtex.os, "geteuid", lambda: 1000, raising=False)
    results = tmp_path / "results.json"
    results.write_text(json.dumps(synthetic))
    res = build_report(results, figure_dir, tmp_path / "r" / "proof-check.tex")
    assert res.ok and res.pdf is None
    assert "sudo apt-get install -y --no-install-recommends texlive-latex-base" in res.message
    assert (tmp_path / "r" / "proof-check.tex").exists()


def test_build_report_pdf_false_and_schema_check(synthetic, figure_dir, tmp_path):
    results = tmp_path / "results.json"
    results.write_text(json.dumps(synthetic))
    res = build_report(results, figure_dir, tmp_path / "t.tex", pdf=False)
    assert res == BuildResult(None, True, f"wrote {tmp_path / 't.tex'}", [])
    results.write_text(json.dumps({**synthetic, "schema": 2}))
    with pytest.raises(ValueError, match="schema"):
        build_report(results, figure_dir, tmp_path / "t.tex", pdf=False)


def test_log_parsing_finds_wrapped_undefined_references():
    label = "claim:" + "x" * 60 + "-tail"
    line = f"LaTeX Warning: Reference `{label}' on page 3 undefined on input line 120."
    wrapped = "\n".join(line[i:i + 79] for i in range(0, len(line), 79))  # TeX wraps log lines at 79
    log = (wrapped + "\n\n"
           "LaTeX Warning: Citation `knuth' on page 1 undefined on input line 5.\n"
           "Package hyperref Warning: Token not allowed in a PDF string\n"
           "LaTeX Warning: There were undefined references.\n")
    warnings = rbuild._log_warnings(log)
    assert len(warnings) == 3
    assert warnings[0] == line
    assert "knuth" in warnings[1] and "There were undefined references" in warnings[2]


# ----- building PDFs ------------------------------------------------------------------------------------
@needs_tex
def test_build_pdf_synthetic_end_to_end(synthetic, figure_dir, tmp_path):
    tex = render_tex(synthetic, figure_dir, tmp_path / "out" / "proof-check.tex")
    res = build_pdf(tex, timeout=120)
    assert res.ok, res.message
    assert res.warnings == []
    assert res.pdf == tmp_path / "out" / "proof-check.pdf"
    assert res.pdf.read_bytes()[:4] == b"%PDF"
    assert (tmp_path / "out" / "build" / "proof-check.log").exists()


def _overfull_boxes(log: str) -> list[float]:
    """The widths (pt) by which the boxes of a LaTeX log are overfull."""
    return [float(w) for w in re.findall(r"^Overfull \\[hv]box \(([\d.]+)pt too \w+\)", log, flags=re.M)]


@pytest.fixture()
def stress(synthetic) -> dict:
    """The synthetic document plus a claim with long lists, long tokens, wide tables and math in labels and captions."""
    doc = copy.deepcopy(synthetic)
    token = "verify/paper/claims/" + "very_long_identifier_without_spaces_" * 6 + ".py"
    wide = [{f"column_number_{j}_with_a_long_name": (i * 1.234567891234 if j % 3 else f"{token[:40]}-{i}")
             for j in range(13)} for i in range(400)]
    doc["claims"]["stress"] = _claim(
        "verified", "verified", "4 Motion strategies", ["alpha-1"],
        title="Long lists, long tokens and wide tables",
        statement="A statement with an unbreakable token " + token + " and a number 1.2345678912345678e-300.",
        methods=[{"name": "a_method_with_a_very_long_name_" * 3, "status": "verified", "detail": "detail " + token}],
        evidence={
            "states": wide, "path": token, "numbers": [i / 7 for i in range(3000)],
            "by_stratum": {f"stratum number {k} with a long name": {"n": k, "agree": k, "worst_gap": 1e-9 * k,
                                                                   "note": token} for k in range(30)},
            "certificate": {"verdict": True, "domain": {"r": ["0", "10"], "xi": ["1", "1"], "z0": ["-5/2", "-11/100"]},
                            "nested": {"a": {"b": {"c": {"d": {"e": list(range(50))}}}}}},
            "mixed": [[0.191, "captured", 0.887, 0.461], [0.429, "switch", 0.428, 1.091]] * 30,
            "reason_" * 8: "a key longer than a label " + token,
        },
        derivation=[{"label": "area $x^2$ of the disc", "latex": r"\pi r^2"},
                    {"label": r"\dot x \;(\omega,\nu)", "latex": r"\dot x = v"}],
        figures=[{"file": "fig_ok.png", "caption": "Time Pi_P(Ve) saves over Pi_P(Ve_max) on R_S' - R_S (rho_v = 0.6)."}],
    )
    return doc


@needs_tex
@pytest.mark.slow
def test_stress_report_has_no_wide_overfull_box(stress, figure_dir, tmp_path):
    """Long lists, tokens and tables stay on the page: no box in the log is overfull by more than 10 pt."""
    tex = render_tex(stress, figure_dir, tmp_path / "out" / "proof-check.tex")
    res = build_pdf(tex, timeout=180)
    assert res.ok, res.message
    log = (tmp_path / "out" / "build" / "proof-check.log").read_text(encoding="latin-1")
    boxes = _overfull_boxes(log)
    assert not [w for w in boxes if w > 10.0], sorted(boxes)[-5:]
    source = tex.read_text()
    assert r"area \ensuremath{x^2} of the disc:" in source
    assert r"\ensuremath{R_S' - R_S}" in source
    assert re.search(r"400 (rows|items)", source) and "3000 values" in source


def test_every_figure_has_a_caption_that_is_not_its_file_name(stress, figure_dir, tmp_path):
    tex = render_tex(stress, figure_dir, tmp_path / "p.tex").read_text()
    captions = re.findall(r"\\caption\{(.*)\}\n", tex)
    included = re.findall(r"\\(?:includegraphics|reportfigure)\[[^]#]*\]\{([^}#]*)\}", tex)   # not the macro's own
    assert included and len(captions) == len(included)
    for caption, path in zip(captions, included):
        text = caption.split(r"{\footnotesize")[0].strip()
        assert text and Path(path).stem not in _unescape_path(text) and not text.startswith(r"\emph{No caption")


@needs_tex
def test_build_report_catalogue_end_to_end(catalogue, tmp_path):
    results = tmp_path / "results.json"
    results.write_text(json.dumps(catalogue))
    res = build_report(results, tmp_path / "figures", tmp_path / "reports" / "proof-check.tex")
    assert res.ok and res.warnings == [], res.message
    assert res.pdf.read_bytes().startswith(b"%PDF")


@needs_tex
def test_build_pdf_reports_errors_and_undefined_references(tmp_path):
    broken = tmp_path / "broken.tex"
    broken.write_text("\\documentclass{article}\\begin{document}\\undefinedmacro\\end{document}\n")
    res = build_pdf(broken, timeout=60)
    assert not res.ok and res.pdf is None and "Undefined control sequence" in res.message
    dangling = tmp_path / "dangling.tex"
    dangling.write_text("\\documentclass{article}\\begin{document}See \\ref{nowhere}.\\end{document}\n")
    res = build_pdf(dangling, timeout=60)
    assert not res.ok
    assert any("nowhere" in w for w in res.warnings)
    assert any("There were undefined references" in w for w in res.warnings)


def test_nested_evidence_shows_floats_to_six_digits():
    """Long floats in one-line JSON evidence ran off the page (overfull boxes); results.json keeps every digit."""
    s = revidence.compact({"hji": 5.926250589460475, "rows": [{"e": 0.05835057587890047}], "n": 3, "inf": float("inf")})
    assert "5.92625" in s and "5.926250589" not in s and "0.0583506" in s


# ----- structure of the package -----------------------------------------------------------------------
def _report_imports() -> dict[str, set[str]]:
    """Module of ``verify.report`` -> the modules of ``verify.report`` it imports (lazy imports too)."""
    import ast

    import verify.report

    pkg = Path(verify.report.__file__).parent
    graph = {}
    for path in sorted(pkg.glob("*.py")):
        found = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                found |= {node.module.split(".")[0]} if node.module else {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("verify.report."):
                found.add(node.module.split(".")[2])
            elif isinstance(node, ast.Import):
                found |= {a.name.split(".")[2] for a in node.names if a.name.startswith("verify.report.")}
        graph[path.stem] = {m for m in found if (pkg / f"{m}.py").exists()}
    return graph


def test_report_modules_are_layered():
    """Each module of ``verify.report`` has one job and imports only the jobs below it (so never in a circle).

    Circles anywhere in ``verify`` are caught by ``tests/test_imports.py``; this pins the report's layers.
    """
    graph = _report_imports()
    below = {  # module -> the report modules it may import
        "escape": set(), "tex": set(), "records": set(), "equations": {"escape"}, "evidence": {"escape"},
        "findings": set(), "graph": {"escape", "records", "findings"},
        "context": {"escape", "equations", "records", "graph", "findings"}, "atlas": {"context"}, "robustness": set(),
        "render": {"atlas", "context", "escape", "evidence", "robustness", "site"},   # site: each claim's page name
        "build": {"atlas", "render", "robustness", "tex"},
        "html_evidence": {"evidence"}, "site": {"atlas", "context", "graph", "html_evidence", "records"},
        "__init__": {"build", "graph", "render", "tex"},
    }
    assert set(graph) == set(below)  # in particular no latex.py: it was split by job
    for module, uses in graph.items():
        assert uses <= below[module], (module, uses - below[module])


def test_statuses_are_declared_only_by_status():
    """No report module, nor the template, keeps its own table of status meanings or colours."""
    import verify.report
    from verify.report.render import TEMPLATE_DIR, TEMPLATE_NAME

    pkg = Path(verify.report.__file__).parent
    for path in pkg.glob("*.py"):
        text = path.read_text(encoding="utf-8")
        for s in Status:
            assert s.colour not in text and s.meaning not in text, (path.name, s)
        assert "STATUS_COLOURS" not in text and "STATUS_MEANING" not in text, path.name
    template = (TEMPLATE_DIR / TEMPLATE_NAME).read_text(encoding="utf-8")
    assert not any(s.meaning in template for s in Status)
    # the only status colours the template spells out are those of an unknown status
    assert set(re.findall(r"\\(?:definecolor|colorlet)\{st(?:text)?(\w+)\}", template)) == {"unknown"}


def test_each_method_is_listed_once_in_its_claims_section(synthetic, figure_dir, tmp_path):
    """A pending method that the check also reports (as skipped) is one row, marked pending, not a second list."""
    doc = copy.deepcopy(synthetic)
    doc["claims"]["beta_2"].update(
        planned_methods=["dense-sampling", "occlusion", "never-reported"], pending=["occlusion", "interval-arithmetic"],
        methods=[{"name": "dense-sampling", "status": "verified", "detail": "n = 4096"},
                 {"name": "occlusion", "status": "skipped", "detail": "not implemented"}])
    tex = render_tex(doc, figure_dir, tmp_path / "p.tex").read_text()
    start = tex.index(rf"\label{{{rescape.claim_label('beta_2')}}}")
    section = tex[start:tex.index(r"\subsection", start)]
    assert section.count("{occlusion}") == 1 and "pending: not implemented" in section
    assert section.count("interval-\\allowbreak{}arithmetic") == 1   # pending, not reported: named once
    assert section.count("never-\\allowbreak{}reported") == 1         # declared, not reported: named once
    assert section.count("dense-\\allowbreak{}sampling") == 1


# ----- checks that can fail (issue 15) -----------------------------------------------------------------------------
def test_the_robustness_section_shows_controls_power_and_faults(tmp_path):
    from verify.report.robustness import load_faults, robustness_context
    ctl = {"shifted": {}, "touching": {}, "margin": 0.25, "passed": True}
    doc = {"schema": 1, "claims": {
        "a": {"status": "certified", "expected": "certified", "methods": [], "evidence": {
            "proof": {"steps": [{"verdict": True, "min_lower_bound": 0.25, "negative_control": ctl}]},
            "power": {"dense": {"TS scaled radially outward": 1e-4, "BS moved": None, "samples": 400,
                                "meaning": "m", "ladder": {"hi": 0.1}}}}}}}
    faults = {"schema": 1, "kind": "fault-injection", "valid": True, "total": 2, "detected": 1, "rate": 0.5,
              "by_module": {"certify": {"faults": 2, "detected": 1, "rate": 0.5}}, "code_hash": "abc", "seconds": 9.0,
              "survivors": [{"id": "eqfault", "module": "certify", "note": "n", "reason": "equivalent: never reached"}]}
    ctx = robustness_context(doc, faults)
    assert ctx["controls"][0]["count"] == 1 and ctx["controls"][0]["margin"] == 0.25 and ctx["all_passed"]
    assert {o["what"]: o["eps"] for o in ctx["power"][0]["objects"]} == {"TS scaled radially outward": 1e-4,
                                                                         "BS moved": None}
    (tmp_path / "faults.json").write_text(json.dumps(faults))
    assert load_faults(tmp_path / "faults.json")["total"] == 2
    (tmp_path / "bad.json").write_text("{}")
    assert load_faults(tmp_path / "bad.json") is None and load_faults(tmp_path / "none.json") is None
    tex = render_tex(doc, tmp_path, tmp_path / "r.tex", faults=faults).read_text()
    assert "checks that can fail" in tex and "eqfault" in tex and "never reached" in tex
    assert "No fault-injection run" in render_tex(doc, tmp_path, tmp_path / "n.tex").read_text()
