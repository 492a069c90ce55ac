"""`lisa-acq design`: the scan design found by the exact model, its report, figures and data; with
the jitter switched off it approaches 2 R_d as the analytic design does; its numbers do not
depend on the thread count."""

import json
import subprocess

from conftest import FMU_DIR, LISA_ACQ

URAD = 1e-6


def design(out, *args):
    run = subprocess.run([LISA_ACQ, "design", "--quick", "--out", str(out), "--system", str(FMU_DIR / "single_scan.ssp"),
                          *map(str, args)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return json.loads((out / "design.json").read_text()), run.stdout


def test_the_quick_design_of_both_controllers(tmp_path):
    d, out = design(tmp_path)
    assert [c["controller"] for c in d["controllers"]] == [0, 1]
    for c in d["controllers"]:
        assert [round(s["speed"] / URAD, 9) for s in c["speeds"]] == [30, 200]
        for s in c["speeds"]:
            a, e = s["analytic"], s["exact"]
            # The paper's design: Eq. P_tot gives 4.55 % at its width.
            assert abs(a["p_fail"] - d["target"]) < 1e-9
            # The chosen width is allowed, below the largest allowed, and least in T_ms of those tried there.
            assert e["track_width"] <= s["largest_allowed"] * (1 + 1e-12)
            # The golden-section search compared widths at the same runs; the chosen one had the least T_ms.
            compare = d["sampling"]["compare"]
            compared = {v["track_width"]: v["t_ms"] for v in s["evaluations"] if v["runs"] == compare}
            assert len(compared) >= 4 and compared[e["track_width"]] == min(compared.values())
            assert e["high"] - e["p_fail"] <= d["sampling"]["precision"] or e["inside"] >= d["sampling"]["report_most"] * 0.99
            assert abs(s["analytic"]["exact"]["track_width"] - a["track_width"]) < 1e-15
            lo, value, hi = (s["effective_rd"][k] for k in ("low", "value", "high"))
            assert value is None or (lo is None or lo <= value) and (hi is None or value <= hi)
        best = c["speeds"][c["best"]]
        assert best["exact"]["t_ms"] == min(s["exact"]["t_ms"] for s in c["speeds"])
        # Six parameters, each at -10 % and +10 %.
        assert len(c["sensitivity"]) == 12 and {s["factor"] for s in c["sensitivity"]} == {0.9, 1.1}
    report = (tmp_path / "report.md").read_text()
    assert report.count("The design to fly") == 2 and "Made by `lisa-acq design --quick" in report
    # Each speed's row says whether the analytic design keeps its exact P_fail within the target.
    sections = report.split("## Controller ")[1:]
    for c, section in zip(d["controllers"], sections):
        for s in c["speeds"]:
            row = next(line for line in section.splitlines()
                       if line.startswith(f"| {s['speed'] / URAD:g} | {s['rd'] / URAD:.3f} |"))
            within = s["analytic"]["exact"]["high"] <= d["target"]
            assert ("| yes |" in row) == within and ("| no: overshoots |" in row) == (not within), row
    assert out.count("The design to fly") == 2
    for tag in (0, 1):
        for figure in ("bounds", "search_time", "effective_rd", "tornado"):
            svg = (tmp_path / f"design_c{tag}_{figure}.svg").read_text()
            assert svg.startswith("<svg") and "<text" in svg


def test_without_jitter_the_exact_design_approaches_2_rd_as_the_analytic_one(tmp_path):
    d, _ = design(tmp_path, "--controller", "low", "--speeds", 200, "--jitter", "none", "--no-sensitivity")
    (s,) = d["controllers"][0]["speeds"]
    assert s["analytic"]["track_width"] == 2 * s["rd"]
    ratio = s["largest_allowed"] / (2 * s["rd"])
    assert 0.9 <= ratio <= 1.07, ratio
    assert abs(s["exact"]["track_width"] / (2 * s["rd"]) - 1) < 0.1, s["exact"]


def test_the_design_does_not_depend_on_the_thread_count(tmp_path):
    args = ["--controller", "mid", "--speeds", 200, "--no-sensitivity"]
    one, _ = design(tmp_path / "one", *args, "--threads", 1)
    two, _ = design(tmp_path / "two", *args, "--threads", 2)
    assert one == two
