#!/usr/bin/python3
"""Process-level tests of gyro-report's figures (--plots, --plot-format) and
HTML report (--html): runs the real program and checks the files it writes.

    check_figures.py --exe build/.../gyro-report --fixtures tests/fixtures \
                     --examples examples/campaign CASE

- PNGs are decoded here (zlib + the five PNG row filters, standard library
  only): the expected 1000 x 680 size, a white background, several colours.
- SVGs parse as XML, have a <title> and a <desc> naming the axis labels.
- PDFs start with %PDF- and end with %%EOF.
- The HTML parses, holds the tables and one inline <svg> per figure, and
  refers to nothing outside itself (no http(s), no src=, only #fragment
  hrefs and url(#...)); headless Chromium renders it to a screenshot of the
  asked size that is not blank, and its rendered DOM holds the tables and SVGs.

Standard library only (Debian's /usr/bin/python3). Exit 0 when the case
passes, 77 (skipped) when Chromium is not installed for the Chromium case,
otherwise 1 with a message saying what differed.
"""

import html.parser
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zlib

import reporttest as rt
from reporttest import Failure, Skipped, check, run, run_ok  # noqa: F401  (check_prediction.py uses them too)

PAGE = (1000, 680)
EXAMPLE_NS = [10, 50, 100, 500, 1000]
SVG_NS = "{http://www.w3.org/2000/svg}"


# --- PNG ----------------------------------------------------------------------

# Decoded PNGs by (path, inode, size, mtime): a script that checks one file
# more than once (check_png, then its colours) decodes it once.
_PNG_CACHE = {}


def decode_png(path):
    """Returns (width, height, bpp, rows) with rows a list of bytes, RGB(A) 8-bit."""
    st = os.stat(path)
    key = (os.path.abspath(path), st.st_ino, st.st_size, st.st_mtime_ns)
    if key not in _PNG_CACHE:
        _PNG_CACHE[key] = _decode_png(path)
    width, height, bpp, rows = _PNG_CACHE[key]
    return width, height, bpp, list(rows)


def _add_bytes(x, y):
    """x + y mod 256 in each byte of two equal-length byte strings (as one
    big-integer add with the carries between bytes cut off)."""
    n = len(x)
    a, b = int.from_bytes(x, "little"), int.from_bytes(y, "little")
    low7 = int.from_bytes(b"\x7f" * n, "little")
    high = int.from_bytes(b"\x80" * n, "little")
    return bytearray((((a & low7) + (b & low7)) ^ ((a ^ b) & high)).to_bytes(n, "little"))


def _decode_png(path):
    with open(path, "rb") as f:
        data = f.read()
    check(data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG signature")
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        check(zlib.crc32(kind + body) == crc, f"{path}: bad CRC in chunk {kind!r}")
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
        pos += 12 + length
    check(ihdr is not None, f"{path}: no IHDR")
    width, height, depth, colour, _, _, interlace = ihdr
    check(depth == 8 and colour in (2, 6) and interlace == 0,
          f"{path}: expected 8-bit RGB/RGBA non-interlaced, got depth {depth} colour type {colour}")
    bpp = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * bpp
    check(len(raw) == height * (stride + 1), f"{path}: image data has {len(raw)} bytes, expected "
          f"{height * (stride + 1)}")
    # The five row filters (PNG spec 9.2), one loop per filter type.
    rows, prev = [], bytearray(stride)
    for y in range(height):
        ftype = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if ftype == 1:  # Sub
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 255
        elif ftype == 2:  # Up
            line = _add_bytes(line, prev)
        elif ftype == 3:  # Average
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + (a + prev[i]) // 2) & 255
        elif ftype == 4:  # Paeth
            for i in range(stride):
                b = prev[i]
                if i >= bpp:
                    a, c = line[i - bpp], prev[i - bpp]
                else:
                    a = c = 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
        else:
            check(ftype == 0, f"{path}: unknown filter {ftype} on row {y}")
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


def png_stats(path):
    """(width, height, corner RGB, distinct colours, fraction of non-white pixels)."""
    width, height, bpp, rows = decode_png(path)
    colours, non_white, total = set(), 0, 0
    for y in range(0, height, 2):
        row = rows[y]
        for x in range(0, width, 2):
            px = row[x * bpp:x * bpp + 3]
            colours.add(px)
            total += 1
            if px != b"\xff\xff\xff":
                non_white += 1
    return width, height, tuple(rows[0][0:3]), len(colours), non_white / total


def check_png(path):
    w, h, corner, ncol, ink = png_stats(path)
    check((w, h) == PAGE, f"{path}: {w}x{h}, expected {PAGE[0]}x{PAGE[1]}")
    check(corner == (255, 255, 255), f"{path}: corner pixel {corner}, expected a white page")
    check(ncol >= 20, f"{path}: only {ncol} distinct colours: blank or unstyled?")
    check(0.01 < ink < 0.5, f"{path}: {ink:.1%} of the page is ink: blank or a dark page?")


# --- SVG / PDF ------------------------------------------------------------------

def check_svg(path, labels):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise Failure(f"{path}: not XML: {e}")
    check(root.tag == SVG_NS + "svg", f"{path}: root element {root.tag}, expected svg")
    size = (root.get("width"), root.get("height"))
    check(size == tuple(str(v) for v in PAGE), f"{path}: size {size}, expected {PAGE} (px, as the PNG)")
    title = root.find(SVG_NS + "title")
    desc = root.find(SVG_NS + "desc")
    check(title is not None and title.text, f"{path}: no <title>")
    check(desc is not None and desc.text, f"{path}: no <desc>")
    for label in labels:
        check(label in desc.text or label in title.text, f"{path}: '{label}' not in title/desc: {desc.text!r}")
    drawn = sum(1 for el in root.iter() if el.tag in (SVG_NS + "path", SVG_NS + "use"))
    check(drawn > 50, f"{path}: only {drawn} path/use elements: nothing drawn?")
    return title.text


def check_pdf(path):
    with open(path, "rb") as f:
        data = f.read()
    check(data.startswith(b"%PDF-"), f"{path}: does not start with %PDF-")
    check(data.rstrip().endswith(b"%%EOF"), f"{path}: does not end with %%EOF")
    check(b"/Page" in data, f"{path}: no page object")


YAW_LABELS = ["Time since the first reading, t (s)", "Yaw (deg)"]
AVG_LABELS = ["Samples for the bias estimate, N (log scale)", "Average drift slope (deg/s)"]
MAX_LABELS = ["Samples for the bias estimate, N (log scale)", "Maximum drift slope (deg/s)"]


def expected_figures(ns):
    figs = {f"yaw_n{n}": YAW_LABELS for n in ns}
    figs["average_slope"] = AVG_LABELS
    figs["max_slope"] = MAX_LABELS
    return figs


# --- cases ------------------------------------------------------------------------

def case_plots_all_formats():
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "new", "figures")  # created by gyro-report
        _, err = run_ok(rt.EXAMPLES, "--plots", out, "-q")
        check(err == "", f"-q: expected a quiet stderr, got {err!r}")
        figs = expected_figures(EXAMPLE_NS)
        want = {f"{stem}.{ext}" for stem in figs for ext in ("png", "svg", "pdf")}
        got = set(os.listdir(out))
        check(got == want, f"files: missing {sorted(want - got)}, unexpected {sorted(got - want)}")
        for stem, labels in figs.items():
            check_png(os.path.join(out, stem + ".png"))
            title = check_svg(os.path.join(out, stem + ".svg"), labels)
            check_pdf(os.path.join(out, stem + ".pdf"))
            if stem.startswith("yaw_n"):
                n = int(stem[5:])
                check(f"N = {n}," in title, f"{stem}.svg: title {title!r} does not name N = {n}")
                fig = 3 + EXAMPLE_NS.index(n)
                check(f"paper Fig. {fig}" in title, f"{stem}.svg: title {title!r}: expected paper Fig. {fig}")
                desc = ET.parse(os.path.join(out, stem + ".svg")).getroot().find(SVG_NS + "desc").text
                for r in range(1, 6):
                    check(f"Round {r}" in desc, f"{stem}.svg: legend lacks 'Round {r}': {desc!r}")
            else:
                # Fig. 8/9: a log N axis labelled at every N of the campaign.
                desc = ET.parse(os.path.join(out, stem + ".svg")).getroot().find(SVG_NS + "desc").text
                ticks = ", ".join(str(n) for n in EXAMPLE_NS)
                check(f"x axis (log) ticks: {ticks}" in desc, f"{stem}.svg: N ticks {ticks} not in {desc!r}")


def case_plot_format_subset():
    with tempfile.TemporaryDirectory() as tmp:
        run_ok(os.path.join(rt.FIX, "campaign"), "--plots", tmp, "--plot-format", "SVG, png", "-q")
        got = sorted(os.listdir(tmp))
        want = sorted(f"{s}.{e}" for s in ("yaw_n10", "yaw_n100", "yaw_n1000", "average_slope", "max_slope")
                      for e in ("svg", "png"))
        check(got == want, f"--plot-format svg,png: files {got}, expected {want}")
    rc, _, err = run(os.path.join(rt.FIX, "campaign"), "--plot-format", "png")
    check(rc == 2 and "--plots" in err, f"--plot-format without --plots: exit {rc}, expected 2; {err!r}")
    for bad, what in (("png,gif", "'gif'"), ("png,png", "twice"), ("", "''")):
        rc, _, err = run(os.path.join(rt.FIX, "campaign"), "--plots", "unused", "--plot-format", bad)
        check(rc == 2, f"--plot-format {bad!r}: exit {rc}, expected 2 (usage)")
        check(what in err, f"--plot-format {bad!r}: stderr does not say {what}: {err!r}")


def case_rounds_plots():
    with tempfile.TemporaryDirectory() as tmp:
        _, err = run_ok("--rounds", os.path.join(rt.FIX, "paper", "regression_rounds.csv"), "--plots", tmp,
                        "--plot-format", "svg")
        got = sorted(os.listdir(tmp))
        check(got == ["average_slope.svg", "max_slope.svg"], f"--rounds: files {got}, expected Fig. 8 and 9 only")
        check("Fig. 3-7" in err and "not" in err, f"--rounds: no note that Fig. 3-7 are not drawn: {err!r}")
        check_svg(os.path.join(tmp, "average_slope.svg"), AVG_LABELS)


def case_plots_unwritable():
    with tempfile.TemporaryDirectory() as tmp:
        blocker = os.path.join(tmp, "file")
        open(blocker, "w").close()
        rc, _, err = run(os.path.join(rt.FIX, "campaign"), "--plots", os.path.join(blocker, "sub"))
        check(rc == 1, f"--plots under a file: exit {rc}, expected 1")
        check("cannot create the plots directory" in err, f"--plots under a file: message {err!r}")


def sanitized():
    """True when gyro-report is an ASan build (its memory use is not comparable)."""
    with open(rt.EXE, "rb") as f:
        return b"__asan_init" in f.read()


def case_large_log_streamed():
    # A 2e6-row log (~55 MB): holding its rows (16 bytes each) or its text
    # would pass 45 MB of peak memory; streaming + decimation stays far under.
    import resource
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "big.csv")
        with open(log, "w") as f:
            f.write("# gyro-drift log v1\n# samples: 100\n# round: 1\nseq,t_s,yaw_deg\n")
            step = 200000
            for start in range(0, 2000000, step):
                f.write("".join(f"{i},{i * 0.015:.6f},{0.3 * math.sin(i / 50000.0):.6f}\n"
                                for i in range(start, start + step)))
        out = os.path.join(tmp, "fig")
        run_ok(log, "--plots", out, "--plot-format", "png", "-q")
        check_png(os.path.join(out, "yaw_n100.png"))
        peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
        if not sanitized():
            check(peak_mb < 45, f"peak memory {peak_mb:.0f} MB for a {os.path.getsize(log) / 1e6:.0f} MB log: "
                  "rows held instead of streamed?")


class PageParser(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags, self.attrs, self.text = {}, [], []
        self.svg_titles, self._in_title_of_svg, self._svg_depth = [], False, 0

    def handle_starttag(self, tag, attrs):
        self.tags[tag] = self.tags.get(tag, 0) + 1
        self.attrs.extend((tag, k, v or "") for k, v in attrs)
        if tag == "svg":
            self._svg_depth += 1
        if tag == "title" and self._svg_depth:
            self._in_title_of_svg = True

    def handle_endtag(self, tag):
        if tag == "svg":
            self._svg_depth -= 1
        if tag == "title":
            self._in_title_of_svg = False

    def handle_data(self, data):
        self.text.append(data)
        if self._in_title_of_svg:
            self.svg_titles.append(data)


def check_self_contained(page, path):
    for bad in ("http://", "https://", "//cdn", "<script", "<link", "<img", "<iframe", "@import"):
        check(bad not in page, f"{path}: contains {bad!r}: not self-contained")
    p = PageParser()
    p.feed(page)
    for tag, key, value in p.attrs:
        check(key != "src", f"{path}: <{tag} src={value!r}>: refers to another file")
        if key in ("href", "xlink:href"):
            check(value.startswith("#"), f"{path}: <{tag} {key}={value!r}>: not a fragment of the page")
    for ref in re.findall(r"url\(([^)]*)\)", page):
        check(ref.startswith("#"), f"{path}: url({ref}) refers outside the page")
    ids = re.findall(r'\bid="([^"]+)"', page)
    dup = sorted({i for i in ids if ids.count(i) > 1})
    check(not dup, f"{path}: duplicate ids {dup[:5]} (figures would share glyphs/clips)")
    return p


def make_html(tmp):
    page_path = os.path.join(tmp, "report.html")
    run_ok(rt.EXAMPLES, "--html", page_path, "-q")
    with open(page_path, encoding="utf-8") as f:
        return page_path, f.read()


def case_html_self_contained():
    with tempfile.TemporaryDirectory() as tmp:
        path, page = make_html(tmp)
        check(page.startswith("<!DOCTYPE html>"), f"{path}: no doctype")
        p = check_self_contained(page, path)
        check(p.tags.get("svg", 0) == len(EXAMPLE_NS) + 2,
              f"{path}: {p.tags.get('svg', 0)} inline SVGs, expected {len(EXAMPLE_NS) + 2}")
        check(p.tags.get("table", 0) == len(EXAMPLE_NS) + 1,
              f"{path}: {p.tags.get('table', 0)} tables, expected {len(EXAMPLE_NS) + 1} (summary + one per N)")
        text = "".join(p.text)
        for n in EXAMPLE_NS:
            check(f"N = {n} (5 runs)" in text, f"{path}: no section for N = {n}")
        check("Average drift slope against N (paper Fig. 8)" in p.svg_titles, f"{path}: Fig. 8 missing")
        check("Maximum drift slope against N (paper Fig. 9)" in p.svg_titles, f"{path}: Fig. 9 missing")
        # the numbers of the tables are the JSON report's, at 4 decimals
        import json
        out, _ = run_ok(rt.EXAMPLES, "--json", "-", "-q")
        report = json.loads(out)
        for cond in report["conditions"]:
            for key in ("slope", "intercept"):
                cell = f"{cond['average'][key]:.4f}"
                check(cell in text, f"{path}: average {key} {cell} of N = {cond['samples']} not in the page")
            check(f"{cond['max_slope']:.4f}" in text, f"{path}: max slope of N = {cond['samples']} not in the page")
        red = report["reduction"]
        check(f"{red['average_slope_percent']:.2f} %" in text, f"{path}: the average-slope reduction is missing")


def case_html_rounds_note():
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "r.html")
        run_ok("--rounds", os.path.join(rt.FIX, "paper", "regression_rounds.csv"), "--html", path, "-q")
        with open(path, encoding="utf-8") as f:
            page = f.read()
        p = check_self_contained(page, path)
        check(p.tags.get("svg", 0) == 2, f"{path}: {p.tags.get('svg', 0)} SVGs, expected Fig. 8 and 9 only")
        check("Fig. 3-7" in "".join(p.text), f"{path}: no note that Fig. 3-7 need logs")
        check("0.0198" in page and "83.33 %" in page, f"{path}: the paper's 0.0198 / 83.33 % are not on the page")


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        exe = shutil.which(name)
        if exe:
            return exe
    raise Skipped("Chromium is not installed (Debian package chromium; scripts/install-deps.sh installs it)")


def chromium_args(profile):
    return ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            f"--user-data-dir={profile}"]


def case_html_chromium():
    exe = chromium()
    with tempfile.TemporaryDirectory() as tmp:
        path, _ = make_html(tmp)
        url = "file://" + os.path.abspath(path)
        shot = os.path.join(tmp, "out.png")
        p = subprocess.run([exe, *chromium_args(os.path.join(tmp, "profile1")), f"--screenshot={shot}",
                            "--window-size=1200,2000", url], capture_output=True, text=True, timeout=120)
        check(os.path.exists(shot), f"chromium wrote no screenshot (exit {p.returncode}):\n{p.stderr[-2000:]}")
        w, h, corner, ncol, ink = png_stats(shot)
        check((w, h) == (1200, 2000), f"screenshot is {w}x{h}, expected 1200x2000")
        check(ncol >= 50, f"screenshot has only {ncol} distinct colours: blank page?")
        check(ink > 0.05, f"screenshot is {ink:.1%} ink: blank page?")
        p = subprocess.run([exe, *chromium_args(os.path.join(tmp, "profile2")), "--dump-dom", url],
                           capture_output=True, text=True, timeout=120)
        dom = p.stdout
        check(dom.count("<table") == len(EXAMPLE_NS) + 1, f"rendered DOM: {dom.count('<table')} tables")
        check(dom.count("<svg") == len(EXAMPLE_NS) + 2, f"rendered DOM: {dom.count('<svg')} SVGs")
        check("Summary over N" in dom, "rendered DOM: no summary heading")


if __name__ == "__main__":
    sys.exit(rt.main(__doc__, globals(), folders=("fixtures", "examples")))
