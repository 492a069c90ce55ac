"""`lisa-acq reproduce --quick`, as CI runs it: every figure and the report are written, the
report sets our numbers beside the paper's, a second run resumes from the stored campaigns, and
report.html shows every figure in a real browser (Debian's chromium, driven by playwright)."""

import shutil
import subprocess

import pytest
from playwright.sync_api import sync_playwright

from conftest import LISA_ACQ, ROOT

FIGURES = ["fig2_jitter.svg", "fig3_rd_track_width.svg", "fig4_p_fail_track_width.svg", "fig5_p_fail_speed.svg",
           "fig6_search_time_speed.svg", "fig7_search_time_track_width.svg"]


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    subprocess.run([LISA_ACQ, "reproduce", "--quick", "--out", str(out)], check=True, capture_output=True)
    return out


def test_the_html_report_shows_every_figure_in_a_browser(reproduction):
    chromium = shutil.which("chromium")
    assert chromium, "tests/run installs Debian's chromium"
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
        page = browser.new_page(viewport={"width": 1366, "height": 768})  # a laptop screen
        problems = []
        page.on("console", lambda m: problems.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: problems.append(str(e)))
        page.goto((reproduction / "report.html").as_uri())
        figures = page.eval_on_selector_all("figure", """fs => fs.map(f => {
            const svg = f.querySelector('svg'), box = svg ? svg.getBoundingClientRect() : null;
            return {name: f.querySelector('figcaption').textContent, width: box ? box.width : 0,
                    height: box ? box.height : 0, lines: svg ? svg.querySelectorAll('polyline, line').length : 0,
                    marks: svg ? svg.querySelectorAll('circle, rect, polygon').length : 0,
                    texts: svg ? svg.querySelectorAll('text').length : 0}; })""")
        overflow = page.evaluate("document.documentElement.scrollWidth > window.innerWidth + 1")
        target = ROOT / "target" / "report"
        target.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(target / "report.png"), full_page=True)
        browser.close()
    assert [f["name"] for f in figures] == FIGURES
    for f in figures:
        # Drawn, scaled into the column, with axes (lines and tick labels) and data on them.
        assert 300 < f["width"] <= 1366 and f["height"] > 150, f
        assert f["lines"] >= 4 and f["texts"] >= 6 and f["marks"] + f["lines"] > 10, f
    assert not overflow, "the page scrolls sideways on a laptop screen"
    assert problems == []


def test_results_json_holds_every_figure_as_the_report_prints_it(reproduction):
    """results.json is the reproduction as data (studies::figures::Reproduction): every figure,
    with the numbers report.md prints from it."""
    import json
    data = json.loads((reproduction / "results.json").read_text())
    report = (reproduction / "report.md").read_text()
    for figure in ["fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "constellation"]:
        assert data[figure] is not None, figure
    assert data["quick"] is True
    assert [c for c, _ in data["fig2"]["controllers"]] == [0, 1]  # the FMU's controller values
    assert len(data["fig4"]["panels"]) == 2
    # Quick: four speeds per controller, each with three campaigns.
    assert len(data["fig5"]["points"]) == 8 == len(data["fig6"]["points"])
    for point in data["fig5"]["points"]:
        p = point["exact"]["p_fail"]
        assert p["low"] <= p["value"] <= p["high"] and p["trials"] > 0
        assert f"{100 * p['value']:.3f} % [{100 * p['low']:.3f}, {100 * p['high']:.3f}] ({p['successes']} / {p['trials']})" in report
    for s in data["constellation"]["systems"]:
        assert f"| {s['system']} | {s['runs']} | {s['established']} | {s['mean']:.2f} |" in report


def test_quick_reproduction_writes_every_figure_and_the_report(reproduction):
    out = reproduction
    for name in FIGURES + ["report.md", "report.html", "results.json"]:
        assert (out / name).stat().st_size > 500, name
    report = (out / "report.md").read_text()
    for heading in ["## Fig. 2", "## Fig. 3", "## Fig. 4", "## Fig. 5", "## Fig. 6", "## Fig. 7", "## Constellation"]:
        assert heading in report
    assert "| 500 | 1.868 | 1.8 |" in report  # R_d beside the paper's
    assert "Clopper-Pearson" in report
    # The campaigns are kept: a second reproduction reuses them and writes the same numbers.
    def figures_4_to_7(text):
        return text.split("## Fig. 4")[1].split("## Constellation")[0].split("Total time")[0]

    before = figures_4_to_7(report)
    campaigns = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in (out / "campaigns").iterdir()}
    subprocess.run([LISA_ACQ, "reproduce", "--quick", "--figure", "4", "--figure", "5", "--figure", "6", "--figure", "7",
                    "--out", str(out)], check=True, capture_output=True)
    again = (out / "report.md").read_text()
    assert figures_4_to_7(again) == before
    # Nothing was recomputed: every campaign file is as the first run left it.
    assert {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in (out / "campaigns").iterdir()} == campaigns
