"""`lisa-acq design`: the scan design found by the exact model, robust across an uncertainty set of
the jitter beside the nominal one, its report, figures and data; with the jitter switched off it
approaches 2 R_d as the analytic design does; its numbers do not depend on the thread count."""

import json
import subprocess

from conftest import FMU_DIR, LISA_ACQ

URAD = 1e-6


def run_design(out, *args):
    return subprocess.run([LISA_ACQ, "design", "--quick", "--out", str(out), "--system", str(FMU_DIR / "single_scan.ssp"),
                           *map(str, args)], capture_output=True, text=True)


def design(out, *args):
    run = run_design(out, *args)
    assert run.returncode == 0, run.stderr
    return json.loads((out / "design.json").read_text()), run.stdout


NOMINAL = {"sigma_n": 1.0, "tau": 1.0}
NONE = {"sigma_n": 0.0, "tau": 1.0}


def test_the_quick_design_of_both_controllers(tmp_path):
    d, out = design(tmp_path)
    assert [c["controller"] for c in d["controllers"]] == [0, 1]
    # The default set: sigma_n x0.5 to x1.5, the correlation times x0.5 to x2, and no jitter.
    assert d["robust"] == {"sigma_n": [0.5, 1.5], "tau": [0.5, 2.0], "no_jitter": True}
    corners = [{"sigma_n": a, "tau": t} for a in (0.5, 1.5) for t in (0.5, 2.0)]
    compare = d["sampling"]["compare"]
    for c in d["controllers"]:
        assert [round(s["speed"] / URAD, 9) for s in c["speeds"]] == [30, 200]
        for s in c["speeds"]:
            a = s["analytic"]
            # The paper's design: Eq. P_tot gives 4.55 % at its width.
            assert abs(a["p_fail"] - d["target"]) < 1e-9
            assert s["nominal"]["set"] == [NOMINAL] and s["robust"]["set"] == [NOMINAL, *corners, NONE]
            step = 0.25 * 0.5 ** d["sampling"]["bisections"]
            nominal, robust = s["nominal"], s["robust"]
            for f in (nominal, robust):
                e = f["exact"]
                # The width the search chose, stepped down while its final evaluation put a bound of
                # its set above the target; then none does.
                chosen = e["track_width"] / (1 - step * f["backed_off"])
                for x in (e, *f["across"]):
                    assert x["track_width"] == e["track_width"]
                    if x["jitter"] in f["set"]:
                        assert x["high"] <= d["target"], x
                        assert x["high"] - x["p_fail"] <= d["sampling"]["precision"] or x["runs"] >= d["sampling"]["report_most"]
                    else:
                        assert x["runs"] == compare, x
                # Every jitter of the robust set, and no jitter, at the chosen width; flagged past 2 R_d.
                assert [x["jitter"] for x in f["across"]] == [*corners, NONE]
                assert f["gap_filling"] == (e["track_width"] > 2 * s["rd"])
                if f["largest_allowed"] is not None:
                    # The largest allowed width was allowed at every jitter of the set.
                    decided = [v for v in f["evaluations"] if v["track_width"] == f["largest_allowed"]]
                    for j in f["set"]:
                        assert any(v["jitter"] == j and v["high"] <= d["target"] for v in decided), (j, decided)
            # The nominal design: the golden-section search compared widths in [0.7, 1] of the largest
            # allowed at the same runs and the nominal jitter; it chose the one of least T_ms.
            largest = nominal["largest_allowed"] * (1 + 1e-12)
            chosen = nominal["exact"]["track_width"] / (1 - step * nominal["backed_off"])
            compared = {v["track_width"]: v["t_ms"] for v in nominal["evaluations"]
                        if v["runs"] == compare and v["jitter"] == NOMINAL and 0.69 * largest <= v["track_width"] <= largest}
            w = min(compared, key=lambda w: abs(w - chosen))
            assert len(compared) >= 4 and abs(w - chosen) < 1e-12 * chosen and compared[w] == min(compared.values())
            # The robust design minimises the same T_ms over fewer widths: the nominal optimum where
            # the set allows it, else the largest width the set allows (no search of its own for T_ms).
            chosen = robust["exact"]["track_width"] / (1 - step * robust["backed_off"])
            if robust["largest_allowed"] is None:
                assert abs(chosen - nominal["exact"]["track_width"]) < 1e-12 * chosen
            else:
                assert abs(chosen - robust["largest_allowed"]) < 1e-12 * chosen
                assert robust["largest_allowed"] < nominal["exact"]["track_width"]
            assert abs(s["analytic"]["exact"]["track_width"] - a["track_width"]) < 1e-15
            lo, value, hi = (s["effective_rd"][k] for k in ("low", "value", "high"))
            assert value is None or (lo is None or lo <= value) and (hi is None or value <= hi)
            # Seven parameters, each at -10 % and +10 %, and the hard-sphere camera, at the robust design.
            t = s["tornado"]
            assert len(t["changes"]) == 15 and {x["factor"] for x in t["changes"]} == {0.9, 1.1, None}
            assert t["reference"]["track_width"] == s["robust"]["exact"]["track_width"]
            assert all(x["at_design"]["runs"] == compare for x in t["changes"])
        best = c["speeds"][c["best"]]
        assert best["robust"]["exact"]["t_ms"] == min(s["robust"]["exact"]["t_ms"] for s in c["speeds"])
        nominal = c["speeds"][c["best_nominal"]]
        assert nominal["nominal"]["exact"]["t_ms"] == min(s["nominal"]["exact"]["t_ms"] for s in c["speeds"])
        # The model uncertainty of the design to fly: three models side by side, and their spread.
        u = c["model_uncertainty"]
        assert [m for m, _ in u["models"]] == ["exact", "hsm-camera", "hsm"]
        p = [e["p_fail"] for _, e in u["models"]]
        assert abs(u["spread"] - (max(p) - min(p))) < 1e-12
    report = (tmp_path / "report.md").read_text()
    assert report.count("The design to fly") == 2 and "Made by `lisa-acq design --quick" in report
    assert "Uncertainty set of the robust designs (`--robust`): sigma_n x0.5 to x1.5" in report
    assert "## For the architect" in report and report.count("Model uncertainty at that design") == 2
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
    # Without jitter every jitter of the set is none: the nominal design is the robust one.
    assert s["robust"] is None
    assert s["analytic"]["track_width"] == 2 * s["rd"]
    ratio = s["nominal"]["largest_allowed"] / (2 * s["rd"])
    assert 0.9 <= ratio <= 1.07, ratio
    assert abs(s["nominal"]["exact"]["track_width"] / (2 * s["rd"]) - 1) < 0.1, s["nominal"]["exact"]


def test_the_nominal_design_trusts_the_jitter_and_the_set_is_an_option(tmp_path):
    d, out = design(tmp_path / "n", "--controller", "mid", "--speeds", 200, "--no-sensitivity", "--nominal")
    (s,) = d["controllers"][0]["speeds"]
    assert d["robust"] is None and s["robust"] is None
    # The nominal design is still evaluated without jitter, for the flag.
    assert [x["jitter"] for x in s["nominal"]["across"]] == [NONE]
    assert "Nominal designs only (`--nominal`)" in (tmp_path / "n" / "report.md").read_text()
    d, _ = design(tmp_path / "r", "--controller", "mid", "--speeds", 200, "--no-sensitivity", "--sigma-n-range", "0.8,1.2",
                  "--tau-range", "1,1", "--exclude-no-jitter")
    assert d["robust"] == {"sigma_n": [0.8, 1.2], "tau": [1.0, 1.0], "no_jitter": False}
    (s,) = d["controllers"][0]["speeds"]
    assert s["robust"]["set"] == [NOMINAL, {"sigma_n": 0.8, "tau": 1.0}, {"sigma_n": 1.2, "tau": 1.0}]
    for args, message in [(["--sigma-n-range", "1.5,0.5"], "--sigma-n-range: 1.5,0.5"),
                          (["--tau-range", "2"], "--tau-range: [2.0]: expected two factors"),
                          (["--tau-range", "0,2"], "'0' for '--tau-range <TAU_RANGE>': 0 lies outside"),
                          (["--robust", "--nominal"], "cannot be used with")]:
        run = run_design(tmp_path / "bad", "--controller", "mid", *args)
        assert run.returncode != 0 and message in run.stderr, run.stderr


def test_the_design_does_not_depend_on_the_thread_count(tmp_path):
    args = ["--controller", "mid", "--speeds", 200]
    one, _ = design(tmp_path / "one", *args, "--threads", 1)
    two, _ = design(tmp_path / "two", *args, "--threads", 2)
    assert one == two
