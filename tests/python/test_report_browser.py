"""The programme report as a person sees it, in a real browser.

Headless Chromium (Debian's `chromium`, installed here with apt-get when it is missing and we
are root, as on CI's fresh machine) opens `report.html` of the shipped acceptance programme:

* `--screenshot` renders the page as a window would (kept in target/test-out/report-browser/);
* `--dump-dom` of a copy with a small checker script appended: after the page's `load` event
  the script writes, for every image, whether it decoded (`complete`, natural size > 0) and
  whether its box lies inside its figure's, and for every table whether it overflows its
  container; the test reads that back from the dumped DOM.

Why this way: no DevTools protocol (no remote-debugging port, no websocket client, no extra
package), only Chromium's own command-line modes, which run the page to its load event and
exit; `--virtual-time-budget` lets the load finish deterministically. The report itself has
no script; the checker only reads the layout.
"""

import html
import json
import os
import pathlib
import shutil
import struct
import subprocess
import tempfile

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
RIG = REPO / "target" / "release" / "rig"
KEEP = REPO / "target" / "test-out" / "report-browser"

def layout_checker(body):
    """A script for the end of a page: after its `load` event it runs `body` (JavaScript that
    fills `out`) and writes `out` as JSON into a <pre id="layout-check">, for `layout_found`."""
    return (
        "<script>\nwindow.addEventListener('load', () => {\n" + body + "\n"
        "  const pre = document.createElement('pre');\n"
        "  pre.id = 'layout-check';\n"
        "  pre.textContent = JSON.stringify(out);\n"
        "  document.body.appendChild(pre);\n"
        "});\n</script>\n"
    )


def layout_found(r):
    """What a `layout_checker` wrote, from a `--dump-dom` run's result `r`."""
    start = r.stdout.find('<pre id="layout-check">')
    assert start >= 0, "the checker did not run: " + r.stderr[-2000:]
    end = r.stdout.find("</pre>", start)
    return json.loads(html.unescape(r.stdout[start + len('<pre id="layout-check">'):end]))


CHECKER = layout_checker("""\
  const inside = (r, b) => r.left >= b.left - 0.5 && r.right <= b.right + 0.5 && r.top >= b.top - 0.5 && r.bottom <= b.bottom + 0.5;
  const out = {images: [], tables: [], page: {scroll: document.documentElement.scrollWidth, client: document.documentElement.clientWidth}};
  for (const img of document.images) {
    const r = img.getBoundingClientRect();
    out.images.push({alt: img.alt, complete: img.complete, natural: [img.naturalWidth, img.naturalHeight],
                     shown: [r.width, r.height], inside: inside(r, img.parentElement.getBoundingClientRect())});
  }
  for (const t of document.querySelectorAll('table')) {
    const r = t.getBoundingClientRect();
    out.tables.push({id: t.id, rows: t.rows.length, scroll: t.scrollWidth, client: t.clientWidth,
                     inside: r.left >= t.parentElement.getBoundingClientRect().left - 0.5 && r.right <= t.parentElement.getBoundingClientRect().right + 0.5});
  }""")


def chromium():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    if os.geteuid() != 0:
        pytest.fail("chromium is not installed and this is not root (apt-get install chromium needs root)")
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    subprocess.run(["apt-get", "update", "-qq"], check=True, env=env)
    subprocess.run(["apt-get", "install", "-y", "-qq", "--no-install-recommends", "chromium"], check=True, env=env)
    path = shutil.which("chromium")
    assert path, "apt-get installed chromium but it is not on PATH"
    return path


def browser(exe, profile, *args):
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", "--no-first-run", f"--user-data-dir={profile}",
             "--hide-scrollbars", "--virtual-time-budget=10000"]
    return subprocess.run([exe, *flags, *args], capture_output=True, text=True, timeout=180)


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", head[16:24])


@pytest.fixture(scope="module")
def report():
    if not RIG.exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "rig"], cwd=REPO, check=True)
    out = pathlib.Path(tempfile.mkdtemp(prefix="gyro-rig-report-"))
    r = subprocess.run([str(RIG), "programme", "run", str(REPO / "programmes" / "dg-acceptance.toml"), "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    yield out
    shutil.rmtree(out, ignore_errors=True)


def test_report_draws_its_table_and_every_plot(report):
    exe = chromium()
    KEEP.mkdir(parents=True, exist_ok=True)
    page = report / "report.html"
    text = page.read_text()
    plots = text.count('src="data:image/png;base64,')
    tests = json.loads((report / "results.json").read_text())["tests"]
    assert plots == 2 * len(tests), f"{plots} embedded plots for {len(tests)} tests"

    with tempfile.TemporaryDirectory() as profile:
        shot = KEEP / "report.png"
        r = browser(exe, profile, f"--screenshot={shot}", "--window-size=1280,2400", page.as_uri())
        assert shot.exists(), r.stderr
        w, h = png_size(shot)
        assert (w, h) == (1280, 2400), (w, h)
        assert shot.stat().st_size > 50_000, "the screenshot is (nearly) blank"

    checked = report / "report-checked.html"
    checked.write_text(text.replace("</body>", CHECKER + "</body>"))
    with tempfile.TemporaryDirectory() as profile:
        r = browser(exe, profile, "--window-size=1280,2400", "--dump-dom", checked.as_uri())
    layout = layout_found(r)
    (KEEP / "layout.json").write_text(json.dumps(layout, indent=1))

    assert len(layout["images"]) == plots
    for img in layout["images"]:
        assert img["complete"] and img["natural"][0] > 0 and img["natural"][1] > 0, f"broken image: {img}"
        assert img["shown"][0] > 300 and img["shown"][1] > 150, f"drawn too small: {img}"
        assert img["inside"], f"image outside its figure: {img}"
    results = [t for t in layout["tables"] if t["id"] == "results"]
    criteria = sum(len(t["criteria"]) for t in tests)
    assert results and results[0]["rows"] == criteria + 1, results
    for t in layout["tables"]:
        assert t["scroll"] <= t["client"] + 1 and t["inside"], f"table outside its box: {t}"
    assert layout["page"]["scroll"] <= layout["page"]["client"], f"the page scrolls sideways: {layout['page']}"
