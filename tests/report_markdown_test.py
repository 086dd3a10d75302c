#!/usr/bin/env python3
"""report.md as a Markdown viewer shows it: `ffconform run` on real failing and passing runs, each report.md
rendered by markdown-it (CommonMark with GitHub's tables, Debian's python3-markdown-it), and the HTML's tables read
back: the summary's counts and backends are report.json's, the failing cases are a table whose rows are the
failing cases of report.json, worst first, with the right column count and values, capped at 50 with a line
counting the rest. GITHUB_STEP_SUMMARY set to a file that holds text: the summary is appended (the text kept);
set to a path that cannot be written: one warning line, and the run's exit status as without it.

Usage: report_markdown_test.py FFCONFORM FIXTURE_DIR SOURCE_DIR WORK_DIR
(FIXTURE_DIR: the build's tests/ folder, holding libfake_osmesa_abort.so and libperturb_osmesa.so)."""
import html.parser
import json
import os
import shutil
import subprocess
import sys
import urllib.parse

try:
    from markdown_it import MarkdownIt
except ImportError:
    # Debian's package lives in the system interpreter's path; CMake may have found another python3 (pyenv).
    if os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3") and os.path.exists("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    sys.exit("report_markdown_test: python3-markdown-it is missing (scripts/install-deps installs it)")

FFCONFORM, FIXTURES, SOURCE, WORK = (os.path.abspath(a) for a in sys.argv[1:5])
COLUMNS = ["case", "status", "max LSB", "differing px", "coverage px", "% of px", "blame", "images", "message"]
NONE = "—"
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL: " + what)
    return condition


class Tables(html.parser.HTMLParser):
    """Every <table> of a page as rows of cells, each cell its text and the hrefs of its links; and the headings,
    paragraphs and list items as text."""

    def __init__(self):
        super().__init__()
        self.tables, self.headings, self.paragraphs, self.items = [], [], [], []
        self.cell = None
        self.text = None

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.tables.append([])
        elif tag == "tr":
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self.cell = {"text": "", "links": [], "header": tag == "th"}
        elif tag == "a" and self.cell is not None:
            self.cell["links"].append(dict(attrs)["href"])
        elif tag in ("h1", "h2", "h3", "p", "li"):
            self.text = (tag, "")

    def handle_endtag(self, tag):
        if tag in ("td", "th"):
            self.tables[-1][-1].append(self.cell)
            self.cell = None
        elif tag in ("h1", "h2", "h3", "p", "li") and self.text:
            {"p": self.paragraphs, "li": self.items}.get(self.text[0], self.headings).append(self.text[1])
            self.text = None

    def handle_data(self, data):
        if self.cell is not None:
            self.cell["text"] += data
        if self.text:
            self.text = (self.text[0], self.text[1] + data)


def render(markdown):
    page = Tables()
    page.feed(MarkdownIt("commonmark").enable(["table", "strikethrough"]).render(markdown))
    return page


def run(args, env=None, expect=None, what=""):
    result = subprocess.run([FFCONFORM, "run"] + args, capture_output=True, text=True,
                            env=dict(os.environ, NO_COLOR="1", **(env or {})), timeout=300)
    if expect is not None:
        check(result.returncode == expect,
              f"{what}: exit {result.returncode}, expected {expect}\n{result.stdout}{result.stderr}")
    return result


def text_of(cells):
    return [c["text"].strip() for c in cells]


def percent_text(p):
    return f"{p:.2f}%" if p == 0 or p >= 0.01 else f"{p:.4f}%"


def blame_text(entry):
    percent = 100.0 * entry["share"]
    share = "<1" if 0 < percent < 0.5 else str(int(percent + 0.5))
    who = "" if entry["light"] is None else f"GL_LIGHT{entry['light']} "
    return f"{who}{entry['term']}: {share}% of the error"


def failing_cases(report):
    """The cases that make the run exit nonzero, worst first, as report.md's docs order them."""
    cases = [c for c in report["cases"] if c["status"] not in ("pass", "xfail")
             and (c["baseline"] is None or c["baseline"]["outcome"] == "new")]
    def key(c):
        broken = c["status"] in ("crash", "timeout", "error")
        lsb = c["max_abs_lsb"] if c["compared"] else -1
        percent = 100.0 * (c["pixels_differing"] + c["coverage_mismatch"]) / c["pixels"] if c["compared"] else -1
        return (not broken, -lsb, -percent)
    return sorted(cases, key=key)  # sorted() is stable: ties keep the run's order


def check_summary(page, report, verdict, what):
    check(page.headings and page.headings[0] == "ffconform run: " + verdict,
          f"{what}: the first heading is {page.headings[:1]}, expected 'ffconform run: {verdict}'")
    counts = next((t for t in page.tables if text_of(t[0])[:2] == ["cases", "passed"]), None)
    if check(counts is not None and len(counts) == 2, f"{what}: no table of counts by status"):
        keys = {"cases": "cases", "passed": "passed", "failed": "failed", "xfail": "xfailed", "xpass": "xpassed",
                "unstable": "unstable", "crashed": "crashed", "timeouts": "timeouts", "errors": "errors"}
        header, values = text_of(counts[0]), text_of(counts[1])
        check(header == list(keys), f"{what}: counts' header {header}")
        got = dict(zip(header, values))
        for column, key in keys.items():
            check(got.get(column) == str(report["summary"][key]),
                  f"{what}: counts {column} = {got.get(column)}, report.json summary.{key} = {report['summary'][key]}")
    backends = next((t for t in page.tables if text_of(t[0]) == ["", "ref", "test"]), None)
    if check(backends is not None, f"{what}: no table of the backends"):
        rows = {text_of(r)[0]: text_of(r)[1:] for r in backends[1:]}
        for field in ("name", "renderer", "version", "driver", "library"):
            row = rows.get("backend" if field == "name" else field)
            check(row == [report["ref"][field], report["test"][field]],
                  f"{what}: backends' {field} row {row}, report.json {[report['ref'][field], report['test'][field]]}")
    s = report["summary"]
    percent = percent_text(100.0 * s["pixels_differing"] / s["pixels"] if s["pixels"] else 0.0)
    for line in (f"Pixels: {s['pixels_differing']} of {s['pixels']} differ ({percent}), {s['coverage_mismatch']} "
                 f"coverage mismatches (drawn on one side only); max {s['max_abs_lsb']} LSB",
                 f"Knife edges: {s['knife_edge_differing']} of the differing pixels"):
        check(any(i.startswith(line) for i in page.items), f"{what}: no line '{line}' in {page.items}")


def check_failing_table(page, report, what, images_as_links=True):
    """The failing cases' table: the rows report.json's failing cases, worst first, at most 50; returns the rows."""
    expected = failing_cases(report)
    table = next((t for t in page.tables if text_of(t[0])[:1] == ["case"]), None)
    if not check(table is not None, f"{what}: no table of failing cases"):
        return []
    check(text_of(table[0]) == COLUMNS, f"{what}: header {text_of(table[0])}, expected {COLUMNS}")
    rows = table[1:]
    check(len(rows) == min(50, len(expected)), f"{what}: {len(rows)} rows for {len(expected)} failing cases")
    for row in rows:
        check(len(row) == len(COLUMNS), f"{what}: a row of {len(row)} cells: {text_of(row)}")
    check([text_of(r)[0] for r in rows] == [c["id"] for c in expected[:len(rows)]],
          f"{what}: rows {[text_of(r)[0] for r in rows]}\n  expected {[c['id'] for c in expected[:len(rows)]]}")
    for row, c in zip(rows, expected):
        cells = dict(zip(COLUMNS, text_of(row)))
        links = dict(zip(COLUMNS, [cell["links"] for cell in row]))
        want = {"case": c["id"], "status": c["status"]}
        if c["compared"]:
            want["max LSB"] = str(c["max_abs_lsb"])
            want["differing px"] = str(c["pixels_differing"])
            want["coverage px"] = str(c["coverage_mismatch"])
            want["% of px"] = percent_text(100.0 * (c["pixels_differing"] + c["coverage_mismatch"]) / c["pixels"])
        else:
            want.update({"max LSB": NONE, "differing px": NONE, "coverage px": NONE, "% of px": NONE})
        want["blame"] = blame_text(c["blame"][0]) if c["blame"] else NONE
        message = (c["failed_side"] + ": " if c["failed_side"] else "") + (c["message"] or "")
        want["message"] = message or NONE
        shown = [c["images"][k] for k in ("diff", "heatmap") if c["images"] and c["images"][k]]
        if images_as_links:
            check([urllib.parse.unquote(h) for h in links["images"]] == shown,
                  f"{what}: {c['id']}: image links {links['images']}, report.json {shown}")
            for rel in shown:
                check(os.path.isfile(os.path.join(report_folder(report), rel)), f"{what}: no image file {rel}")
            want["images"] = " ".join(k for k in ("diff", "heatmap") if c["images"] and c["images"][k]) or NONE
        else:
            check(links["images"] == [], f"{what}: {c['id']}: links in a job summary: {links['images']}")
            want["images"] = " ".join(shown) or NONE
        for column, value in want.items():
            check(cells[column] == value, f"{what}: {c['id']}: {column} '{cells[column]}', expected '{value}'")
    more = len(expected) - len(rows)
    line = f"... and {more} more — see report.json"
    check((line in page.paragraphs) == (more > 0), f"{what}: the line '{line}' is {line in page.paragraphs} ")
    return rows


def report_folder(report):
    return report["_folder"]


def read_report(folder):
    with open(os.path.join(folder, "report.json")) as f:
        report = json.load(f)
    report["_folder"] = folder
    with open(os.path.join(folder, "report.md"), encoding="utf-8") as f:
        return report, f.read()


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    # The test library in a folder whose name holds what Markdown would misread: it is in the backend's name and
    # library path, which report.md shows.
    odd = os.path.join(WORK, "odd |pipe| `tick` *star* _under_ <b>html</b> &amp; $x$ ~del~")
    os.makedirs(odd)
    aborting = os.path.join(odd, "libfake_osmesa_abort.so")
    shutil.copy(os.path.join(FIXTURES, "libfake_osmesa_abort.so"), aborting)

    # 1. 53 cases that fail (the library draws nothing and leaves its frame black: each clear colour's green is
    # its case's LSB difference) and one that crashes (it aborts on a clear colour's red of 0.25); no blame (each
    # case has every pixel different, nothing for blame to split).
    scene = os.path.join(WORK, "md_cap.json")
    greens = [[0, k / 200, 0, 0] for k in range(1, 54)]
    with open(scene, "w") as f:
        json.dump({"name": "md_cap", "size": [4, 4],
                   "objects": [{"type": "triangles", "positions": [[-1, -1, 0], [1, -1, 0], [0, 1, 0]]}],
                   "sweep": {"axes": [{"path": "clear_color", "name": "clear",
                                       "values": greens[:20] + [[0.25, 0, 0, 0]] + greens[20:]}]}}, f)
    summary = os.path.join(WORK, "step-summary.md")
    earlier = "## An earlier step\n\n| kept | table |\n|---|---|\n| a | b |"  # no newline at the end
    with open(summary, "w") as f:
        f.write(earlier)
    out = os.path.join(WORK, "failing")
    run([scene, "--ref", "mesa:llvmpipe", "--test", "osmesa:" + aborting, "--no-cache", "--no-blame",
         "--out", out], env={"GITHUB_STEP_SUMMARY": summary}, expect=3, what="the failing run")
    report, markdown = read_report(out)
    page = render(markdown)
    check_summary(page, report, "ERROR", "failing run's report.md")
    check(report["ref"]["name"] == "mesa:llvmpipe" and report["test"]["name"] == "osmesa:" + aborting,
          "the failing run's report.json names the backends")
    rows = check_failing_table(page, report, "failing run's report.md")
    check(len(rows) == 50 and text_of(rows[0])[1] == "crash", "the failing run: 50 rows, the crash first")
    check(len({text_of(r)[2] for r in rows}) > 10, "the failing run: the rows' max LSB vary (the test measures order)")

    # The job summary: what it held, then the same summary with the images' paths as text.
    with open(summary, encoding="utf-8") as f:
        appended = f.read()
    check(appended.startswith(earlier), "GITHUB_STEP_SUMMARY lost what it held")
    first = render(appended)
    check(first.headings[:2] == ["An earlier step", "ffconform run: ERROR"],
          f"GITHUB_STEP_SUMMARY's headings {first.headings[:2]}")
    check(text_of(first.tables[0][1]) == ["a", "b"], "GITHUB_STEP_SUMMARY: the earlier table changed")
    check_failing_table(render(appended[len(earlier):]), report, "GITHUB_STEP_SUMMARY", images_as_links=False)

    # 2. A planted bug with blame: GL_LIGHT1's linear attenuation 10% larger (tests/fixtures/perturb_osmesa.c).
    out = os.path.join(WORK, "blamed")
    run([os.path.join(SOURCE, "tests/data/blame/attenuation.json"), "--ref", "mesa:llvmpipe",
         "--test", "osmesa:" + os.path.join(FIXTURES, "libperturb_osmesa.so"), "--no-cache", "--no-knife-edge",
         "--out", out], env={"FFCONFORM_PERTURB": "linear_attenuation:1", "GITHUB_STEP_SUMMARY": summary},
        expect=1, what="the planted bug's run")
    report, markdown = read_report(out)
    page = render(markdown)
    check_summary(page, report, "FAILURE", "planted bug's report.md")
    rows = check_failing_table(page, report, "planted bug's report.md")
    check(rows and text_of(rows[0])[6].startswith("GL_LIGHT1 attenuation: "),
          f"the planted bug's blame cell: {text_of(rows[0])[6] if rows else None}")

    # 3. A passing run: the summary, and a line that says no case failed instead of a table.
    out = os.path.join(WORK, "passing")
    run([os.path.join(SOURCE, "tests/data/lit-quad.json"), "--ref", "mesa:llvmpipe", "--test", "mesa:llvmpipe",
         "--no-cache", "--out", out], env={"GITHUB_STEP_SUMMARY": summary}, expect=0, what="the passing run")
    report, markdown = read_report(out)
    page = render(markdown)
    check_summary(page, report, "PASS", "passing run's report.md")
    check(not any(text_of(t[0])[:1] == ["case"] for t in page.tables), "the passing run's report.md has a case table")
    check(page.headings[-1] == "Failing cases (0)" and any(p.startswith("None: every case passed") for p in page.paragraphs),
          f"the passing run's report.md: {page.headings[-1:]}, {page.paragraphs[-1:]}")
    with open(summary, encoding="utf-8") as f:
        headings = render(f.read()).headings
    check([h for h in headings if h.startswith("ffconform run: ")] ==
          ["ffconform run: ERROR", "ffconform run: FAILURE", "ffconform run: PASS"],
          f"GITHUB_STEP_SUMMARY after three runs: {headings}")

    # 4. A job summary that cannot be written: one warning line; the run's reports and exit status as without it.
    missing = os.path.join(WORK, "no-such-folder", "summary.md")
    out = os.path.join(WORK, "unwritable")
    r = run([os.path.join(SOURCE, "tests/data/lit-quad.json"), "--ref", "mesa:llvmpipe", "--test", "mesa:llvmpipe",
             "--no-cache", "--out", out], env={"GITHUB_STEP_SUMMARY": missing}, expect=0, what="an unwritable summary")
    check(r.stderr == f"ffconform: GITHUB_STEP_SUMMARY: warning: cannot append to {missing}: No such file or directory; "
          "no job summary, the run goes on\n", f"an unwritable summary's stderr: {r.stderr!r}")
    check(os.path.isfile(os.path.join(out, "report.md")) and r.stdout.endswith("PASS\n"),
          "an unwritable summary: report.md and the verdict")

    if failures:
        sys.exit(f"report_markdown_test: {len(failures)} checks failed")
    print("report_markdown_test: report.md renders as tables that hold report.json's figures; the job summary appends")


main()
