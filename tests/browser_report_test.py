#!/usr/bin/env python3
"""report.html in a real browser: Debian's chromium, headless, through chromium-driver and python3-selenium.

Runs `ffconform run` against a planted perturbation (tests/fixtures/perturb_osmesa.c, FFCONFORM_PERTURB=spot_cutoff:1:
GL_LIGHT1's cone half a degree wider) on the blame spot scene and a few passing cases, opens the report.html it wrote
from the file system and checks: no console errors; sorted by max LSB the failing case comes first; the status
filter shows the failing case alone; the inspector, moved by a mousemove to the worst pixel, shows the RGBA8 values
report.json and the PNGs (decoded here with zlib) hold there, and the float values of the pixels sidecar; the explain
of that pixel is shown. A screenshot of the case view is saved in the output folder (its path printed).

  browser_report_test.py --ffconform EXE --perturb LIBRARY --scene SCENE.json --out DIR [--bench] [--also PAGE.html ...]

--also: further pages (bench.html, ...) to open, check for console errors and screenshot.
Exit 0 pass, 1 fail, 77 skip (chromium, chromedriver or selenium missing, and FFCONFORM_REQUIRE_BROWSER is not 1).
"""
import argparse
import json
import os
import shutil
import struct
import subprocess
import sys
import time
import zlib

SKIP = 77


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def browser_or_skip():
    missing = []
    chromium = shutil.which("chromium")
    driver = shutil.which("chromedriver")
    if not chromium:
        missing.append("chromium (apt-get install chromium)")
    if not driver:
        missing.append("chromedriver (apt-get install chromium-driver)")
    try:
        import selenium  # noqa: F401
    except ImportError:
        missing.append("selenium for " + sys.executable + " (apt-get install python3-selenium)")
    if missing:
        why = "missing " + ", ".join(missing) + "; scripts/install-deps installs them"
        if os.environ.get("FFCONFORM_REQUIRE_BROWSER") == "1":
            fail(why + " (FFCONFORM_REQUIRE_BROWSER=1: the browser test must run here)")
        print("SKIP: " + why + " (set FFCONFORM_REQUIRE_BROWSER=1 to make this a failure)")
        sys.exit(SKIP)
    return chromium, driver


def read_png(path):
    """8-bit RGB or RGBA PNG, not interlaced -> (width, height, rows top-down of RGBA tuples' bytes)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(path + ": not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
    width, height, depth, color, _, _, interlace = header
    if depth != 8 or color not in (2, 6) or interlace:
        fail(path + ": expected an 8-bit RGB(A) PNG without interlacing, got depth %d colour type %d" % (depth, color))
    bpp = 4 if color == 6 else 3
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(height):
        kind = raw[i]
        line = bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line) if bpp == 4 else b"".join(bytes(line[k:k + 3]) + b"\xff" for k in range(0, stride, 3)))
        prev = line
    return width, height, rows


def pixel_of_png(path, x, y_gl):
    width, height, rows = read_png(path)
    row = rows[height - 1 - y_gl]
    return list(row[x * 4:x * 4 + 4])


def console_errors(driver):
    return [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ffconform", required=True)
    ap.add_argument("--perturb", required=True, help="the planted-perturbation library (perturb_osmesa)")
    ap.add_argument("--scene", required=True, help="a scene the perturbation fails (tests/data/blame/spot.json)")
    ap.add_argument("--out", required=True, help="the test's output folder")
    ap.add_argument("--also", action="append", default=[], help="another page to open, check and screenshot")
    ap.add_argument("--bench", action="store_true",
                    help="also run a small `ffconform bench` and open, check and screenshot its bench.html")
    args = ap.parse_args()
    chromium, driver_path = browser_or_skip()
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By

    shutil.rmtree(args.out, ignore_errors=True)
    os.makedirs(args.out)
    report_dir = os.path.join(args.out, "report")
    env = dict(os.environ, FFCONFORM_PERTURB="spot_cutoff:1", NO_COLOR="1")
    cmd = [args.ffconform, "run", args.scene, "default", "--filter", "blame-spot*", "--filter", "attenuation/constant*",
           "--test", "osmesa:" + args.perturb, "--no-cache", "--keep-images", "--quiet", "--out", report_dir]
    if args.bench:
        # A few-second bench (docs/reference.md, "bench"): two shim profiles at 16x16, one repeat.
        bench_dir = os.path.join(args.out, "bench")
        bench = subprocess.run([args.ffconform, "bench", "shim:spec", "shim:fast", "--size", "16", "--repeat", "1",
                                "--out", bench_dir], capture_output=True, text=True)
        if bench.returncode != 0:
            fail("ffconform bench exited %d: %s" % (bench.returncode, bench.stdout + bench.stderr))
        args.also.append(os.path.join(bench_dir, "bench.html"))
    t0 = time.time()
    run = subprocess.run(cmd, env=env, capture_output=True, text=True)
    print("ffconform run: exit %d, %.1f s" % (run.returncode, time.time() - t0))
    if run.returncode != 1:
        fail("expected exit 1 (a failing case) from " + " ".join(cmd) + "\n" + run.stdout + run.stderr)
    with open(os.path.join(report_dir, "report.json")) as f:
        report = json.load(f)
    failing = [c for c in report["cases"] if c["status"] == "fail"]
    passing = [c for c in report["cases"] if c["status"] == "pass"]
    if len(failing) != 1 or not passing:
        fail("expected one failing case and some passing ones, got %s" % [(c["id"], c["status"]) for c in report["cases"]])
    bad = failing[0]
    x, y = bad["max_at"]["x"], bad["max_at"]["y"]

    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1300"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(driver_path), options=options)
    problems = []
    try:
        page = "file://" + os.path.abspath(os.path.join(report_dir, "report.html"))
        driver.get(page)
        timing = driver.execute_script(
            "var n = performance.getEntriesByType('navigation')[0];"
            "return {load: n ? n.loadEventEnd : null, script: window.ffconformReport && window.ffconformReport.loadMs};")
        print("report.html: %d bytes, load event at %.0f ms, script done at %.0f ms" % (
            os.path.getsize(os.path.join(report_dir, "report.html")), timing["load"] or -1, timing["script"] or -1))
        if not timing["script"]:
            problems.append("the page's script did not run (window.ffconformReport missing)")
        errors = console_errors(driver)
        if errors:
            problems.append("console errors on load: %s" % errors)
        ids = driver.execute_script("return window.ffconformReport.shownIds()")
        if sorted(ids) != sorted(c["id"] for c in report["cases"]):
            problems.append("the table lists %s, report.json %s" % (ids, [c["id"] for c in report["cases"]]))
        # Sorted by max LSB (one click: largest first) the failing case is the first row.
        driver.find_element(By.CSS_SELECTOR, "th[data-key=max_abs_lsb]").click()
        first = driver.find_element(By.CSS_SELECTOR, "#rows tr").get_attribute("data-id")
        if first != bad["id"]:
            problems.append("sorted by max LSB the first row is %r, not the failing case %r" % (first, bad["id"]))
        # The status filter: "pass" hides the failing case, "fail" shows it alone.
        from selenium.webdriver.support.ui import Select
        Select(driver.find_element(By.ID, "f-status")).select_by_value("pass")
        shown = driver.execute_script("return window.ffconformReport.shownIds()")
        if bad["id"] in shown or len(shown) != len(passing):
            problems.append("filtered by status pass the table lists %s" % shown)
        Select(driver.find_element(By.ID, "f-status")).select_by_value("fail")
        shown = driver.execute_script("return window.ffconformReport.shownIds()")
        if shown != [bad["id"]]:
            problems.append("filtered by status fail the table lists %s" % shown)
        # The case view, and the inspector moved to the worst pixel by a mousemove at its position on the ref panel.
        driver.find_element(By.CSS_SELECTOR, "#rows tr").click()
        deadline = time.time() + 5
        while not driver.execute_script("return window.ffconformReport.pixelsLoaded()") and time.time() < deadline:
            time.sleep(0.05)
        if not driver.execute_script("return window.ffconformReport.pixelsLoaded()"):
            problems.append("the pixels sidecar %s did not load" % bad["images"]["pixels"])
        time.sleep(0.1)
        driver.execute_script("""
            var x = arguments[0], y = arguments[1];
            var view = document.querySelector('#panels .panel[data-kind=ref] .view');
            var img = view.querySelector('img.side-ref');
            var r = img.getBoundingClientRect(), s = r.width / img.naturalWidth;
            var cx = r.left + (x + 0.5) * s, cy = r.top + (img.naturalHeight - 1 - y + 0.5) * s;
            view.dispatchEvent(new MouseEvent('mousemove', {clientX: cx, clientY: cy, bubbles: true}));""", x, y)
        table = driver.find_elements(By.ID, "inspector-table")
        if not table:
            problems.append("no inspector table after a mousemove at (%d, %d): %s" % (
                x, y, driver.find_element(By.ID, "inspector").text))
        else:
            at = (int(table[0].get_attribute("data-x")), int(table[0].get_attribute("data-y")))
            if at != (x, y):
                problems.append("the mousemove at the worst pixel (%d, %d) inspected %s" % (x, y, at))

            def row(name):
                cells = driver.find_elements(By.CSS_SELECTOR, "#inspector-table tr[data-row='%s'] td" % name)
                return [c.text for c in cells[:4]]
            shown_ref = [int(v) for v in row("ref.rgba8")]
            shown_test = [int(v) for v in row("test.rgba8")]
            png_ref = pixel_of_png(os.path.join(report_dir, bad["images"]["ref"]), x, y)
            png_test = pixel_of_png(os.path.join(report_dir, bad["images"]["test"]), x, y)
            if shown_ref != bad["ref_at_max"] or shown_ref != png_ref:
                problems.append("ref at (%d, %d): inspector %s, report.json %s, ref PNG %s" % (
                    x, y, shown_ref, bad["ref_at_max"], png_ref))
            if shown_test != bad["test_at_max"] or shown_test != png_test:
                problems.append("test at (%d, %d): inspector %s, report.json %s, test PNG %s" % (
                    x, y, shown_test, bad["test_at_max"], png_test))
            diff = [int(v) for v in row("diff.rgba8")]
            if diff != [t - r for r, t in zip(png_ref, png_test)]:
                problems.append("the inspector's difference %s is not test - ref of the PNGs" % diff)
            floats = [float(v) for v in row("ref.float")]
            # The float readback rounds to the 8-bit value the PNG holds (within one step).
            if any(abs(f * 255 - p) > 1.0 for f, p in zip(floats, png_ref)):
                problems.append("ref float %s does not round to the PNG's %s" % (floats, png_ref))
            if bad["explain"] is None:
                problems.append("report.json has no explain of the failing case's worst pixel")
            else:
                text = driver.find_element(By.ID, "explain-at").text
                if bad["explain"]["verdict"] not in text or "GL_LIGHT1" not in text:
                    problems.append("the inspector at the explained pixel shows no verdict or GL_LIGHT1 terms: %r" % text)
            print("inspector at (%d, %d): ref %s test %s (report.json and PNGs agree)" % (x, y, shown_ref, shown_test))
        blame = driver.find_elements(By.CSS_SELECTOR, "#case .blame .bar")
        if bad["blame"] and len(blame) != len(bad["blame"]):
            problems.append("the blame chart has %d bars, report.json %d entries" % (len(blame), len(bad["blame"])))
        driver.find_element(By.ID, "knife").click() if driver.find_element(By.ID, "knife").is_enabled() else None
        shot = os.path.abspath(os.path.join(args.out, "case-view.png"))
        driver.find_element(By.ID, "case").screenshot(shot)
        print("screenshot of the case view: " + shot)
        errors = console_errors(driver)
        if errors:
            problems.append("console errors: %s" % errors)
        for extra in args.also:
            driver.get("file://" + os.path.abspath(extra))
            load = driver.execute_script(
                "var n = performance.getEntriesByType('navigation')[0]; return n ? n.loadEventEnd : null;")
            print("%s: %d bytes, load event at %.0f ms" % (extra, os.path.getsize(extra), load or -1))
            errors = console_errors(driver)
            if errors:
                problems.append("%s: console errors: %s" % (extra, errors))
            # Every figure on the page is drawn whole: its box has a size and lies inside the page's width.
            for box in driver.execute_script(
                    "return Array.from(document.querySelectorAll('svg')).map(function (e) {"
                    " var r = e.getBoundingClientRect(); return [r.left, r.width, r.height,"
                    " document.documentElement.scrollWidth]; });"):
                left, width, height, page_width = box
                if width <= 0 or height <= 0 or left < 0 or left + width > page_width + 1:
                    problems.append("%s: a figure is not drawn whole: box %s" % (extra, box))
            shot = os.path.abspath(os.path.join(args.out, os.path.splitext(os.path.basename(extra))[0] + ".png"))
            driver.save_screenshot(shot)
            print("screenshot of %s: %s" % (extra, shot))
    finally:
        driver.quit()
    if problems:
        fail("\n  ".join(problems))
    print("PASS")


if __name__ == "__main__":
    main()
