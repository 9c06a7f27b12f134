"""The static site (issue 30): the HTML evidence renderer, the site's pages and links from a small synthetic run, and
the quick run's site in headless Chromium (console errors, network requests, links, overflow, the filter box, the
graph's links, screenshots)."""
from __future__ import annotations

import functools
import html
import http.server
import json
import os
import shutil
import threading
import time
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

from verify.report.html_evidence import LONG_LIST, render_evidence_html
from verify.report.site import build_site, claim_page, finding_page

CHROMIUM, CHROMEDRIVER = Path("/usr/bin/chromium"), Path("/usr/bin/chromedriver")


# ------------------------------------------------------------------------------------------------ the evidence renderer

def test_evidence_html_is_whole():
    long_text = "word " * 4000 + "THE-END"
    values = [i * 0.5 for i in range(5000)]
    ev = {"outer": {"inner": {"deep": {"leaf": 42, "text": long_text}}}, "series": values,
          "records": [{"a": 1, "b": "x"}, {"a": 2, "c": None}], "empty": {}}
    out = html.unescape(render_evidence_html(ev, "claims.x.evidence"))
    assert "not expanded" not in out and "..." not in out
    assert long_text.strip() in out                        # the long string whole
    assert "list of 5000 items" in out                     # the long list summarized ...
    assert json.dumps(values[-1]) in out and '"series"' in out   # ... and whole as JSON, one click away
    fragment = out.split('<details class="json">')[1].split("</details>")[0]   # the list's own fragment
    assert "claims.x.evidence.series" in fragment
    assert json.loads(fragment.split("<pre>")[1].split("</pre>")[0]) == values
    assert out.count("<details") >= 4 and "deep" in out and ">42<" in out
    assert len(values) > LONG_LIST


# ------------------------------------------------------------------------------------------------ pages and links

class _Page(HTMLParser):
    """The links, sources and ids of one page."""

    def __init__(self):
        super().__init__()
        self.refs: list[tuple[str, str, str]] = []   # (tag, attribute, value)
        self.ids: set[str] = set()

    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k == "id":
                self.ids.add(v)
            if k in ("href", "src") and v is not None:
                self.refs.append((tag, k, v))


@functools.lru_cache(maxsize=None)
def _parse(path: Path) -> _Page:
    p = _Page()
    p.feed(path.read_text(encoding="utf-8"))
    return p


def broken_links(site: Path) -> list[str]:
    """Every href/src of every page that does not resolve: a missing file inside the site or beside it (the checks'
    sources), a missing anchor, or anything that would go to the network."""
    bad = []
    for page in sorted(site.rglob("*.html")):
        for _tag, _attr, ref in _parse(page).refs:
            parts = urlsplit(ref)
            if parts.scheme == "data":
                continue
            if parts.scheme or parts.netloc:
                bad.append(f"{page.relative_to(site)}: {ref} (leaves the site)")
                continue
            target = (page.parent / unquote(parts.path)).resolve() if parts.path else page.resolve()
            if not target.exists():
                bad.append(f"{page.relative_to(site)}: {ref} (no such file)")
            elif parts.fragment and target.suffix == ".html" and parts.fragment not in _parse(target).ids:
                bad.append(f"{page.relative_to(site)}: {ref} (no such anchor)")
            elif parts.fragment and target.suffix == ".py":
                n = int(parts.fragment.lstrip("L"))
                if n > len(target.read_text(encoding="utf-8").splitlines()):
                    bad.append(f"{page.relative_to(site)}: {ref} (no such line)")
    return bad


def _synthetic() -> dict:
    claim = {"status": "certified", "expected": "certified", "title": "A lemma", "location": "Lemma 1",
             "statement": "For all $x$, $x^2 \\ge 0$.", "section": "3 Model", "depends": [],
             "methods": [{"name": "sympy", "status": "certified", "detail": "exact"}],
             "evidence": {"facts": {"n": 3, "values": list(range(100))}}, "seconds": 0.1,
             "derivation": [{"label": "x^2", "latex": "\\frac{a}{b} + \\sqrt{x}"}]}
    other = dict(claim, status="refuted", expected="refuted", title="A theorem", depends=["eq-1"],
                 methods=[{"name": "witness", "status": "refuted", "detail": "a counterexample"}], derivation=[])
    return {"schema": 1, "paper": "A paper", "claims": {"eq-1": claim, "theorem-1": other}, "errata": [],
            "findings": [{"id": "f-one", "cause": "the theorem is false", "severity": "false-where-used",
                          "provenance": "own", "claims": ["theorem-1"], "active": True, "claims_refuted": ["theorem-1"],
                          "errata_shown": []}]}


@pytest.fixture(scope="module")
def small_site(tmp_path_factory) -> Path:
    base = tmp_path_factory.mktemp("site-small")
    (base / "results.json").write_text(json.dumps(_synthetic()))
    (base / "figures").mkdir()
    res = build_site(base / "results.json", base / "figures")
    assert res.ok, res.message
    return res.out_dir


def test_small_site_has_every_page_and_resolving_links(small_site):
    for cid in ("eq-1", "theorem-1"):
        assert (small_site / claim_page(cid)).is_file()
    assert (small_site / finding_page("f-one")).is_file()
    assert broken_links(small_site) == []
    index = (small_site / "index.html").read_text()
    assert 'id="filter"' in index and "f-one" in index
    graph = (small_site / "graph.html").read_text()
    assert 'href="claims/eq-1.html"' in graph and 'href="claims/theorem-1.html"' in graph
    page = (small_site / claim_page("eq-1")).read_text()
    assert "<math" in page and "http://" not in page.replace('xmlns="http://www.w3.org/', "")


def test_results_text_cannot_inject_markup(tmp_path):
    """Free text of results.json is escaped everywhere, and a formula whose MathML would carry markup (latex2mathml
    copies \\text{} verbatim) is shown as its escaped source: no page holds an element the results put there."""
    doc = _synthetic()
    bad = "<script>alert(1)</script>"
    claim = doc["claims"]["eq-1"]
    claim.update(title=f"A {bad} lemma", location=bad, statement=f"Text $\\text{{</math>{bad}}}$ and $x^2$.",
                 evidence={bad: {"<img src=x>": bad}})
    claim["methods"][0]["detail"] = bad
    doc["findings"][0]["cause"] = bad
    (tmp_path / "results.json").write_text(json.dumps(doc))
    res = build_site(tmp_path / "results.json", tmp_path)
    assert res.ok, res.message
    pages = list(res.out_dir.rglob("*.html"))
    assert len(pages) >= 3
    for page in pages:
        text = page.read_text()
        assert "<script>alert" not in text and "<img src=x>" not in text, page.name
    assert "&lt;script&gt;" in (res.out_dir / claim_page("eq-1")).read_text()   # shown, as text


def test_site_failure_is_reported_not_raised(tmp_path):
    (tmp_path / "results.json").write_text("{not json")
    res = build_site(tmp_path / "results.json", tmp_path)
    assert not res.ok and "site not built" in res.message


def test_site_never_empties_a_foreign_directory(tmp_path):
    (tmp_path / "results.json").write_text(json.dumps(_synthetic()))
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep")
    res = build_site(tmp_path / "results.json", tmp_path, tmp_path / "mine")
    assert not res.ok and (tmp_path / "mine" / "notes.txt").read_text() == "keep"
    assert build_site(tmp_path / "results.json", tmp_path).ok and build_site(tmp_path / "results.json", tmp_path).ok
    # a directory holding only the browser tests' screenshots is the site's: built there, the screenshots kept
    shots = tmp_path / "fresh" / "_screens"
    shots.mkdir(parents=True)
    (shots / "index-1280x800.png").write_bytes(b"png")
    assert build_site(tmp_path / "results.json", tmp_path, tmp_path / "fresh").ok
    assert (tmp_path / "fresh" / "index.html").is_file() and (shots / "index-1280x800.png").read_bytes() == b"png"
    assert build_site(tmp_path / "results.json", tmp_path, tmp_path / "fresh").ok and (shots / "index-1280x800.png").is_file()


def test_a_failed_build_leaves_the_earlier_site_whole(tmp_path, monkeypatch):
    """The pages go into a fresh sibling directory that replaces the site only when complete: a build that fails
    half-way keeps the earlier site as it was and leaves no temporary directory behind."""
    import verify.report.site as site
    (tmp_path / "results.json").write_text(json.dumps(_synthetic()))
    assert build_site(tmp_path / "results.json", tmp_path).ok
    out = tmp_path / site.SITE_DIR
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    real = site._write_pages

    def half(results, figure_dir, out_dir, atlas):
        real(results, figure_dir, out_dir, atlas)
        (out_dir / "index.html").write_text("half")
        raise OSError("disk full")
    monkeypatch.setattr(site, "_write_pages", half)
    res = build_site(tmp_path / "results.json", tmp_path)
    assert not res.ok and "disk full" in res.message
    assert {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".")) == []


# ------------------------------------------------------------------------------------------------ the quick run's site

@pytest.fixture(scope="module")
def quick_site(quick_run, tmp_path_factory) -> Path:
    """The site the quick pipeline wrote beside its results.json (``make verify``'s path); built here if it did not."""
    out, proc, _ = quick_run
    site = out / "site"
    if not (site / "index.html").exists():
        pytest.fail(f"the quick pipeline wrote no site: {proc['stdout'][-2000:]} {proc['stderr'][-2000:]}")
    return site


def test_quick_site_pages_and_links(quick_site, quick_run):
    _, _, data = quick_run
    for cid in data["claims"]:
        assert (quick_site / claim_page(cid)).is_file(), cid
    for f in data.get("findings", []):
        assert (quick_site / finding_page(f["id"])).is_file(), f["id"]
    assert broken_links(quick_site) == []
    text = "".join(p.read_text() for p in quick_site.rglob("*.html"))
    assert "not expanded" not in text


def _chromium_missing() -> str | None:
    if not (CHROMIUM.exists() and CHROMEDRIVER.exists()):
        return "Chromium is not installed (apt-get install chromium chromium-driver; .ci/run does it as root)"
    try:
        import selenium  # noqa: F401  (optional: only the browser tests need it)
    except ImportError:
        return "selenium is not installed"
    return None


@pytest.fixture(scope="module")
def browser():
    why = _chromium_missing()
    if why:
        pytest.skip(why)
    from selenium import webdriver  # imported here: optional, the other tests run without it
    from selenium.webdriver.chrome.service import Service
    opts = webdriver.ChromeOptions()
    opts.binary_location = str(CHROMIUM)
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1280,800",
                "--disable-background-networking", "--no-first-run", "--disable-extensions"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    try:
        drv = webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=opts)
    except Exception as exc:   # noqa: BLE001  (a browser that does not start: skip with the reason)
        pytest.skip(f"Chromium did not start: {type(exc).__name__}: {str(exc)[:300]}")
    yield drv
    drv.quit()


def _requests(drv) -> list[str]:
    """The URLs requested since the last call (the performance log's Network.requestWillBeSent)."""
    urls = []
    for entry in drv.get_log("performance"):
        msg = json.loads(entry["message"])["message"]
        if msg.get("method") == "Network.requestWillBeSent":
            urls.append(msg["params"]["request"]["url"])
    return urls


def _errors(drv) -> list[str]:
    return [e["message"] for e in drv.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]


def _viewport(drv, width: int, height: int, mobile: bool = False) -> None:
    drv.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                        {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": mobile})


def _overflow(drv) -> int:
    """How far the page is wider than the viewport (px), once its layout has settled: a page just loaded under a
    new device emulation can be measured before its viewport applies, so a positive width is measured again, for
    up to a second (a real overflow stays)."""
    for _ in range(10):
        over = drv.execute_script("return document.documentElement.scrollWidth - document.documentElement.clientWidth;")
        if over <= 0:
            return over
        time.sleep(0.1)
    return over


def test_browser_pages_load_offline(browser, quick_site):
    drv = browser
    _requests(drv), _errors(drv)
    bad = []
    pages = sorted(quick_site.rglob("*.html"))
    for page in pages:
        drv.get(page.as_uri())
        drv.execute_script("return document.readyState")
        errs = _errors(drv)
        off = [u for u in _requests(drv) if not u.startswith(("file://", "data:"))]
        if errs or off:
            bad.append(f"{page.relative_to(quick_site)}: errors {errs} requests {off}")
    assert bad == []
    assert len(pages) > 3


def test_browser_layout_filter_graph_and_screens(browser, quick_site, quick_run):
    drv = browser
    screens = quick_site / "_screens"
    screens.mkdir(exist_ok=True)
    from selenium.webdriver.common.by import By  # imported here: optional (see the browser fixture)
    _viewport(drv, 1280, 800)
    drv.get((quick_site / "index.html").as_uri())
    assert _overflow(drv) <= 0
    drv.save_screenshot(str(screens / "index-1280x800.png"))
    cid = next(iter(quick_run[2]["claims"]))
    box = drv.find_element(By.ID, "filter")
    box.send_keys(cid)
    shown = [r.get_attribute("data-id") for r in drv.find_elements(By.CSS_SELECTOR, "#claims tbody tr")
             if r.is_displayed()]
    assert cid in shown and len(shown) < len(quick_run[2]["claims"])

    drv.get((quick_site / "graph.html").as_uri())
    nodes = drv.find_elements(By.CSS_SELECTOR, "svg a.node")
    assert {n.get_attribute("data-claim") for n in nodes} == set(quick_run[2]["claims"])
    for n in nodes:
        href = n.get_dom_attribute("href")   # an SVG link's href property is an object, not the URL
        assert (quick_site / unquote(href)).is_file() and href == claim_page(n.get_attribute("data-claim")), href
    first = nodes[0].get_attribute("data-claim")
    drv.execute_script("arguments[0].dispatchEvent(new MouseEvent('click', {bubbles: true}));", nodes[0])
    for _ in range(50):   # the click navigates: wait for the claim's page
        if drv.current_url.endswith(claim_page(first)):
            break
        time.sleep(0.05)
    assert drv.current_url.endswith(claim_page(first))

    _viewport(drv, 390, 844, mobile=True)
    worst = max(quick_site.glob("claims/*.html"), key=lambda p: p.stat().st_size)   # the page most likely to overflow
    for page in (quick_site / claim_page(cid), worst):
        drv.get(page.as_uri())
        assert _overflow(drv) <= 0, page.name
    drv.get((quick_site / claim_page(cid)).as_uri())
    drv.save_screenshot(str(screens / f"claim-{cid}-390x844.png"))
    assert (screens / "index-1280x800.png").stat().st_size > 0
    # and where `make verify` writes the site (reports/site/_screens/ of this checkout, gitignored): the place
    kept = Path(__file__).resolve().parents[2] / "reports" / "site" / "_screens"
    kept.mkdir(parents=True, exist_ok=True)
    for shot in screens.glob("*.png"):
        shutil.copy2(shot, kept / shot.name)


def test_browser_over_http(browser, quick_site):
    """From ``python -m http.server``: the index and a claim page fetch nothing but the server's own files."""
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(quick_site))
    handler.log_message = lambda *a, **k: None
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        base = f"http://127.0.0.1:{server.server_address[1]}/"
        drv = browser
        _requests(drv), _errors(drv)
        for rel in ("index.html", claim_page(next(iter(sorted(p.stem for p in (quick_site / 'claims').glob('*.html')))))):
            drv.get(base + rel)
            assert _errors(drv) == []
            assert [u for u in _requests(drv) if not u.startswith((base, "data:"))] == []
    finally:
        server.shutdown()
        server.server_close()


def test_site_alone_builds_fast(quick_run, tmp_path):
    """The site's share of ``make verify`` (at most 15 s, issue 30), measured again from the quick run's results."""
    out, _, _ = quick_run
    t0 = time.monotonic()
    res = build_site(out / "results.json", out / "figures", tmp_path / "site")
    assert res.ok, res.message
    assert time.monotonic() - t0 < 15
    shutil.rmtree(tmp_path / "site", ignore_errors=True)
    assert os.path.exists(out / "results.json")


def test_a_failed_swap_puts_the_earlier_site_and_its_screenshots_back(tmp_path, monkeypatch):
    """If moving the fresh pages into place fails after the earlier site was moved aside, the earlier site (and the
    browser tests' screenshots it held) are put back."""
    import pathlib
    import verify.report.site as site
    (tmp_path / "results.json").write_text(json.dumps(_synthetic()))
    assert build_site(tmp_path / "results.json", tmp_path).ok
    out = tmp_path / site.SITE_DIR
    (out / site.SCREENS).mkdir()
    (out / site.SCREENS / "a.png").write_bytes(b"png")
    index = (out / "index.html").read_bytes()
    real = pathlib.Path.rename

    def rename(self, target):
        if self.name.startswith(".") and not self.name.endswith(".old"):     # the fresh directory's move
            raise OSError("cross-device")
        return real(self, target)
    monkeypatch.setattr(pathlib.Path, "rename", rename)
    assert not build_site(tmp_path / "results.json", tmp_path).ok
    assert (out / "index.html").read_bytes() == index and (out / site.SCREENS / "a.png").read_bytes() == b"png"
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []
