"""Monte Carlo campaigns through the FMUs (exact model): the geometry without jitter,
determinism across thread counts, and resuming an interrupted campaign."""

import csv
import json
import subprocess
import zipfile

import pytest

from conftest import FMU_DIR, LISA_ACQ

URAD = 1e-6


def lisa_acq(*args):
    return subprocess.run([LISA_ACQ, *args], capture_output=True, text=True, check=True).stdout


def records(path):
    lines = path.read_text().splitlines()
    return json.loads(lines[0]), sorted((json.loads(l) for l in lines[1:]), key=lambda r: r["run"])


def test_without_jitter_overlapping_tracks_never_miss(tmp_path):
    results = tmp_path / "r.jsonl"
    out = lisa_acq("mc", "exact", "--speed", "200", "--jitter", "none", "--runs", "60", "--results", str(results))
    assert "P_fail 0.0000 %" in out, out
    _, rs = records(results)
    assert all(r["record"]["detected"] for r in rs if r["record"]["inside"])


@pytest.mark.parametrize("x, found", [(15.0, False), (12.0, True)])
def test_without_jitter_a_receiver_midway_between_separate_tracks_is_missed(tmp_path, x, found):
    # D_t = 6 urad > 2 R_d (4.4 urad at 200 urad/s): along phi = 0 the turns lie at 0, 6, 12, 18 urad.
    trace = tmp_path / "t.csv"
    lisa_acq("simulate", str(FMU_DIR / "single_scan.ssp"), "--set", "a1.str_noise=0", "--set", "a1.torque_noise_asd=0",
             "--set", "m12.track_width=6e-6", "--set", f"l12.rx_dir_x={x * URAD}", "--set", "l12.rx_dir_y=0",
             "--stop", "26", "--stop-when", "c21.detected", "--trace", str(trace), "--trace-interval", "0.5")
    with open(trace) as f:
        last = list(csv.DictReader(f))[-1]
    assert float(last["c21.detected"]) == float(found)


def test_exact_campaigns_give_the_same_records_on_one_and_two_threads(tmp_path):
    one, two = tmp_path / "one.jsonl", tmp_path / "two.jsonl"
    args = ["mc", "exact", "--controller", "mid", "--speed", "30", "--runs", "16"]
    lisa_acq(*args, "--threads", "1", "--results", str(one))
    lisa_acq(*args, "--threads", "2", "--results", str(two))
    assert records(one) == records(two)


def test_a_campaign_resumes_and_ends_where_a_single_run_would(tmp_path):
    resumed, fresh = tmp_path / "resumed.jsonl", tmp_path / "fresh.jsonl"
    base = ["mc", "exact", "--controller", "mid", "--speed", "30", "--seed", "4"]
    lisa_acq(*base, "--runs", "10", "--results", str(resumed))
    first = resumed.read_text().splitlines()
    # Asking for more runs of the same campaign keeps the finished ones and adds the rest.
    out_resumed = lisa_acq(*base, "--runs", "24", "--results", str(resumed))
    assert resumed.read_text().splitlines()[: len(first)] == first
    out_fresh = lisa_acq(*base, "--runs", "24", "--threads", "1", "--results", str(fresh))
    assert records(resumed) == records(fresh)
    assert out_resumed.splitlines()[1] == out_fresh.splitlines()[1]


def test_a_truncated_results_file_is_completed(tmp_path):
    path = tmp_path / "r.jsonl"
    base = ["mc", "exact", "--controller", "mid", "--speed", "30", "--seed", "5", "--runs", "12", "--results", str(path)]
    lisa_acq(*base)
    complete = records(path)
    lines = path.read_text().splitlines()
    # As if the campaign had been killed while writing its ninth result.
    path.write_text("\n".join(lines[:8]) + "\n" + lines[8][: len(lines[8]) // 2])
    lisa_acq(*base)
    assert records(path) == complete


def test_the_open_loop_scan_finds_the_same_receivers_with_and_without_the_light_time(tmp_path):
    # single_scan.ssp turns FarFieldLink's propagation_delay off; with it on, every run waits one
    # light time longer, and the camera frames fall differently on the beam's passes.
    delayed = tmp_path / "delayed.ssp"
    with zipfile.ZipFile(FMU_DIR / "single_scan.ssp") as src, zipfile.ZipFile(delayed, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "SystemStructure.ssd":
                off = b'name="propagation_delay"><ssv:Boolean value="false"/>'
                assert off in data
                data = data.replace(off, b'name="propagation_delay"><ssv:Boolean value="true"/>')
            dst.writestr(item, data)
    base = ["mc", "exact", "--controller", "mid", "--speed", "30", "--seed", "8", "--runs", "60"]
    lisa_acq(*base, "--results", str(tmp_path / "open.jsonl"))
    lisa_acq(*base, "--system", str(delayed), "--results", str(tmp_path / "delayed.jsonl"))
    _, open_loop = records(tmp_path / "open.jsonl")
    _, with_delay = records(tmp_path / "delayed.jsonl")
    pairs = [(a["record"], b["record"]) for a, b in zip(open_loop, with_delay)]
    assert all(a["receiver"] == b["receiver"] for a, b in pairs)
    assert sum(a["detected"] == b["detected"] for a, b in pairs) >= 57
    # Detection times count from emission in both; they differ by where the frames fall.
    window = 1e-6 / 30e-6
    close = [abs(a["time"] - b["time"]) <= 2 * window for a, b in pairs if a["detected"] and b["detected"]]
    assert sum(close) >= 0.9 * len(close) > 40


@pytest.mark.parametrize("controller, speed, runs", [("low", "6", 1000), ("mid", "30", 1000), ("low", "200", 400)])
def test_long_steps_find_what_the_base_step_finds(tmp_path, controller, speed, runs):
    """The exact campaign with long steps (master::LongSteps on the IfpMirror's reach_time and the
    camera's window_end) against the same seeds at the base step throughout, as a master that
    ignores the hints steps: the same receivers found for at least 99.9 % of them, at the same
    times within one camera window."""
    base = ["mc", "exact", "--controller", controller, "--speed", speed, "--seed", "5", "--runs", str(runs)]
    lisa_acq(*base, "--results", str(tmp_path / "long.jsonl"))
    lisa_acq(*base, "--base-steps", "--results", str(tmp_path / "base.jsonl"))
    long_header, long_steps = records(tmp_path / "long.jsonl")
    base_header, base_steps = records(tmp_path / "base.jsonl")
    assert long_header["campaign"]["steps"] == "long, reach with a step's travel" and "steps" not in base_header["campaign"]
    pairs = [(a["record"], b["record"]) for a, b in zip(long_steps, base_steps)]
    assert len(pairs) == runs and all(a["receiver"] == b["receiver"] for a, b in pairs)
    same = sum(a["detected"] == b["detected"] for a, b in pairs)
    assert same >= 0.999 * runs, f"{runs - same} of {runs} outcomes differ"
    window = 1e-6 / (float(speed) * 1e-6)
    both = [(a["time"], b["time"]) for a, b in pairs if a["detected"] and b["detected"]]
    assert all(abs(x - y) <= window for x, y in both)
    assert len(both) > 0.9 * runs
