"""`ptv report` and `ptv analyze --report`: one self-contained HTML page.

Checked twice: by parsing the page here (stdlib html.parser: no script, no
outside resource, every image a PNG whose data inflates to its stated size,
every number cell equal to stats.json), and in a real browser, headless
Chromium (Debian's package; skipped with a message when absent): a checker
script added to a copy of the page (the page itself has none) records from
the DOM whether every image decoded and what the tables hold.
"""
import base64
import html as html_module
import json
import math
import re
import shutil
import struct
import subprocess
import zlib
from html.parser import HTMLParser
from pathlib import Path

import pytest

from conftest import CLIP, cli_error, run_ptv


class Page(HTMLParser):
    def __init__(self, text):
        super().__init__()
        self.tags, self.images, self.cells, self.svgs = [], [], [], 0
        self._cell = None
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append((tag, a))
        if tag == "img":
            self.images.append(a)
        if tag == "svg":
            self.svgs += 1
        if tag == "td" and "data-key" in a:
            self._cell = [a, ""]

    def handle_data(self, data):
        if self._cell is not None:
            self._cell[1] += data

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            self.cells.append((self._cell[0], self._cell[1].strip()))
            self._cell = None


def png_ok(data):
    """A PNG whose IDAT inflates to height rows of (1 + width * channels * depth / 8) bytes."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat = 8, b""
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + n]
        assert zlib.crc32(kind + chunk) == struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])[0], kind
        if kind == b"IHDR":
            w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunk)
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + n
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[colour]
    assert interlace == 0
    return len(zlib.decompress(idat)) == h * (1 + math.ceil(w * channels * depth / 8))


@pytest.fixture(scope="module")
def analyzed(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "run"
    run_ptv("analyze", CLIP / "frames", "--config", CLIP / "config.toml", "--frames", "0:19", "--report", "-q",
            "-o", out)
    return out


def shown_as(text, value):
    """text is value rounded to the significant digits text shows."""
    mantissa = re.sub(r"e.*$", "", text.lower())
    if "." not in mantissa:
        mantissa = mantissa.rstrip("0")  # "380": two significant digits
    digits = len(re.sub(r"^[-0.]*|\.", "", mantissa)) or 1
    if value == 0:
        return float(text) == 0
    unit = 10 ** (math.floor(math.log10(abs(value))) - digits + 1)
    return abs(float(text) - value) <= 0.5 * unit * (1 + 1e-9)


def check_page(html, stats):
    """The page's own promises, checked by parsing it (every run's numbers are `stats`); returns the page."""
    assert "<script" not in html.lower() and "<link" not in html.lower()
    assert not re.search(r"""(src|href)\s*=\s*["'](https?:|//)""", html), "outside resource"
    page = Page(html)
    assert page.images, "no figures"
    for img in page.images:
        assert img["src"].startswith("data:image/png;base64,"), img["src"][:40]
        assert png_ok(base64.b64decode(img["src"].split(",", 1)[1])), img.get("alt")
    checked = 0
    for attrs, text in page.cells:
        key = attrs["data-key"]
        value = stats.get(key)
        if value is None:
            assert text == "-" and "data-value" not in attrs, (key, text)
            continue
        assert float(attrs["data-value"]) == value, key
        assert shown_as(text, value), (key, text, value)  # rounded to the digits shown
        checked += 1
    assert checked >= 6
    return page


def test_analyze_report_is_self_contained_and_holds_the_stats(analyzed):
    html = (analyzed / "report.html").read_text()
    stats = json.loads((analyzed / "stats" / "stats.json").read_text())
    page = check_page(html, stats)
    for section in ("Provenance", "Statistics (region A)", "Figures", "Detections and tracks", "Warnings"):
        assert "<h3>%s</h3>" % section in html
    strip = [i for i in page.images if i.get("alt", "").startswith("frame ")]
    assert len(strip) == 4, [i.get("alt") for i in page.images]
    figures = sorted(p.name for p in (analyzed / "stats").glob("*.png"))
    assert figures and all(any(i.get("alt") == f for i in page.images) for f in figures)
    assert str(CLIP / "frames") in html and "0.1.0" in html  # provenance: the input and the version


def test_report_of_a_campaign_has_the_runs_table(analyzed, tmp_path):
    second = tmp_path / "second"
    shutil.copytree(analyzed, second)
    run_ptv("report", analyzed, second, "--figures", analyzed / "stats", "-q", "-o", tmp_path / "campaign")
    html = (tmp_path / "campaign" / "report.html").read_text()
    assert html.count('<tr data-run="') == 2 and 'id="run-run"' in html and 'id="run-second"' in html
    campaign = html[html.index("<h2>Campaign figures</h2>"):html.index('<section id="run-run"')]
    assert campaign.count("<img ") == len(list((analyzed / "stats").glob("*.png")))
    stats = json.loads((analyzed / "stats" / "stats.json").read_text())
    check_page(html, stats)


def test_report_refuses_a_folder_without_stats(tmp_path):
    (tmp_path / "empty").mkdir()
    msg = cli_error("report", tmp_path / "empty", "-o", tmp_path / "out")
    assert "empty: no stats.json" in msg and not (tmp_path / "out").exists()


CHECKER = """<script>
window.addEventListener('load', () => {
  const imgs = [...document.images];
  const cells = [...document.querySelectorAll('td[data-key]')].map(td =>
      [td.dataset.key, td.dataset.value === undefined ? null : td.dataset.value, td.textContent.trim()]);
  document.body.setAttribute('data-check', JSON.stringify({
    images: imgs.length,
    decoded: imgs.filter(i => i.complete && i.naturalWidth > 0 && i.naturalHeight > 0).length,
    svgs: document.querySelectorAll('svg').length,
    cells: cells}));
});
</script>"""


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)
    return None


def test_report_in_headless_chromium(analyzed, tmp_path):
    exe = chromium()
    if exe is None:
        pytest.skip("chromium is not installed (Debian: chromium, scripts/install-deps.sh): browser check skipped")
    html = (analyzed / "report.html").read_text()
    checked = tmp_path / "checked.html"
    checked.write_text(html.replace("</body>", CHECKER + "\n</body>"))
    p = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--v=0",
                        "--user-data-dir=%s" % (tmp_path / "profile"), "--virtual-time-budget=10000",
                        "--dump-dom", checked.as_uri()], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    m = re.search(r'data-check="([^"]*)"', p.stdout)
    assert m, p.stdout[-2000:]
    result = json.loads(html_module.unescape(m.group(1)))
    page = Page(html)
    assert result["images"] == len(page.images) and result["decoded"] == result["images"], result
    assert result["svgs"] == page.svgs
    stats = json.loads((analyzed / "stats" / "stats.json").read_text())
    for key, value, text in result["cells"]:
        if stats.get(key) is None:
            assert value is None and text == "-"
        else:
            assert float(value) == stats[key] and shown_as(text, stats[key]), (key, text)
    console = [l for l in p.stderr.splitlines() if "CONSOLE" in l]
    assert not console, console
