"""`lisa-acq reproduce --quick`, as CI runs it: every figure and the report are written, the
report sets our numbers beside the paper's, and a second run resumes from the stored campaigns."""

import subprocess

from conftest import LISA_ACQ


def test_quick_reproduction_writes_every_figure_and_the_report(tmp_path):
    out = tmp_path / "reproduce"
    subprocess.run([LISA_ACQ, "reproduce", "--quick", "--out", str(out)], check=True, capture_output=True)
    for name in ["fig2_jitter.svg", "fig3_rd_track_width.svg", "fig4_p_fail_track_width.svg",
                 "fig5_p_fail_speed.svg", "fig6_search_time_speed.svg", "fig7_search_time_track_width.svg", "report.md"]:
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
