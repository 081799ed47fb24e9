"""The documentation site as a reader sees it, in a real browser.

scripts/site.sh builds it into target/site/ (./test.sh runs it before pytest). Headless
Chromium, as for the programme's report (test_report_browser.py: the same flags, the same
dump-the-DOM checker), opens the home page from disk and the Python API page:

* the home page (the README): its picture decodes and is drawn across the text column, and
  the navigation lists every page of mkdocs.yml's nav;
* no page of the site loads anything from outside it (a web font, a script from a CDN would
  fail on a closed network and leak a reader's visit on an open one);
* the Python API page holds every public name of `gyro_rig` (`__all__`) under its own heading,
  rendered from the stubs and docstrings.
"""

import json
import pathlib
import re
import tempfile

import gyro_rig

from test_report_browser import browser, chromium, layout_checker, layout_found

REPO = pathlib.Path(__file__).resolve().parents[2]
SITE = REPO / "target" / "site"
KEEP = REPO / "target" / "test-out" / "site-browser"

CHECKER = layout_checker("""\
  const text = document.querySelector('.md-content').getBoundingClientRect();
  const out = {images: [], nav: [], text_width: text.width};
  for (const img of document.querySelectorAll('.md-content img')) {
    const r = img.getBoundingClientRect();
    out.images.push({src: img.getAttribute('src'), complete: img.complete,
                     natural: [img.naturalWidth, img.naturalHeight], shown: [r.width, r.height]});
  }
  for (const a of document.querySelectorAll('.md-nav--primary a.md-nav__link')) {
    out.nav.push(a.getAttribute('href'));
  }""")


def site():
    assert (SITE / "index.html").is_file(), f"{SITE}: no site: run scripts/site.sh (./test.sh does)"
    return SITE


def nav_pages():
    """The nav's pages as the site's HTML files (index.md is the home page, README.md the contents)."""
    text = (REPO / "mkdocs.yml").read_text()
    nav = text.split("\nnav:\n", 1)[1]
    pages = re.findall(r"^\s+- (?:[^:\n]+: )?([\w.-]+\.md)\s*$", nav, re.M)
    return {"contents.html" if p == "README.md" else p[:-3] + ".html" for p in pages}


def layout(exe, page):
    """The checker's findings on a copy of `page` beside it (so its relative links resolve)."""
    checked = page.with_name("_layout-check-" + page.name)
    checked.write_text(page.read_text().replace("</body>", CHECKER + "</body>"))
    try:
        with tempfile.TemporaryDirectory() as profile:
            r = browser(exe, profile, "--window-size=1400,1000", "--dump-dom", checked.as_uri())
    finally:
        checked.unlink()
    return layout_found(r)


def test_the_home_page_draws_its_picture_and_lists_every_page():
    exe = chromium()
    KEEP.mkdir(parents=True, exist_ok=True)
    found = layout(exe, site() / "index.html")
    (KEEP / "index-layout.json").write_text(json.dumps(found, indent=1))
    shots = [i for i in found["images"] if i["src"].startswith("viewer-")]
    assert len(shots) == 1, found["images"]
    shot = shots[0]
    assert shot["complete"] and shot["natural"] == [1600, 1000], f"the picture did not decode: {shot}"
    assert shot["shown"][0] >= 0.9 * found["text_width"], f"the picture is drawn small: {shot}, {found['text_width']}"
    linked = {h.split("#")[0] for h in found["nav"]}
    missing = sorted(nav_pages() - linked)
    assert not missing, f"the navigation lacks {missing}"
    with tempfile.TemporaryDirectory() as profile:
        r = browser(exe, profile, f"--screenshot={KEEP / 'index.png'}", "--window-size=1400,1800",
                    (site() / "index.html").as_uri())
    assert (KEEP / "index.png").stat().st_size > 50_000, "the screenshot is (nearly) blank: " + r.stderr[-2000:]


def test_no_page_loads_anything_from_outside_the_site():
    outside = re.compile(r"<(?:link|script|img|iframe)\b[^>]*\b(?:href|src)=\"(?:https?:)?//", re.I)
    pages = [p for p in site().glob("*.html")]
    assert len(pages) >= len(nav_pages()), pages
    offenders = {p.name: outside.findall(p.read_text())[:3] for p in pages if outside.search(p.read_text())}
    assert not offenders, f"pages that load from outside the site: {offenders}"


def test_the_python_api_page_has_every_public_name():
    text = (site() / "python-api.html").read_text()
    missing = [n for n in gyro_rig.__all__ if f'id="gyro_rig.{n}"' not in text]
    assert not missing, f"python-api.html has no heading for {missing}"
    # A docstring from the stubs (the extension has no Python source) and one from _api.py.
    assert "The deck's joint state" in text
    assert "The result of" in text
    # The Rust reference the page beside it links to is there.
    assert (site() / "rust" / "gyro_rig" / "index.html").is_file()
