"""The acquisition at the communication steps a user's system simulator picks: the scanner's
re-pointing applies the camera's centroid to the deflection of the line of sight it was measured
against (centroid_time), not to the deflection when the detection reaches the mirror, so the
link closes at every step up to 50 ms; the camera warns once when a step exceeds its max_step."""

import json
import subprocess
import sys

import pytest

from conftest import FMU_DIR, LISA_ACQ, ROOT

STEPS = [0.0025, 0.005, 0.01, 0.02, 0.05]
MAX_STEP = 0.0025  # half the 5 ms window of the systems' cameras
EVENTS = ["receiver_hit", "receiver_pointed", "scanner_detects", "scanner_pointed", "established"]


def run(tmp_path, step, *options):
    """The arm's timeline at `step` (with `options` for the master) and what lisa-acq said."""
    summary = tmp_path / f"s{step}{''.join(options)}.json"
    trace = tmp_path / f"t{step}{''.join(options)}.csv"
    out = subprocess.run([LISA_ACQ, "run", str(FMU_DIR / "arm.ssp"), "--step", str(step), "--summary", str(summary),
                          "--trace", str(trace), "--trace-interval", "1", "--plot", str(tmp_path / "p.svg"),
                          *options], capture_output=True, text=True, check=True)
    (arm,) = json.loads(summary.read_text())["arms"]
    return arm["timeline"], out.stderr


@pytest.fixture(scope="module")
def timelines(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("steps")
    return {step: run(tmp, step) for step in STEPS}


@pytest.mark.parametrize("step", STEPS)
def test_the_arm_is_established_at_every_step_each_phase_close_to_the_fine_one(timelines, step):
    (timeline, _), (reference, _) = timelines[step], timelines[STEPS[0]]
    assert all(timeline[e] is not None for e in EVENTS), timeline
    phase = lambda t: [t[EVENTS[0]]] + [t[b] - t[a] for a, b in zip(EVENTS, EVENTS[1:])]  # noqa: E731
    for name, ours, fine in zip(EVENTS, phase(timeline), phase(reference)):
        # Beyond the camera's max_step the first detection depends on the step, as its warning
        # says: a pass the windows of held light miss is found on a later one. Every phase after
        # it does not.
        if name == EVENTS[0] and step > MAX_STEP:
            continue
        # Every phase within two steps, but the last: the re-pointing lands between communication
        # points, so the new beam leaves at the next one, and the lock is seen at the point after
        # the window that locks.
        allowed = (3 if name == "established" else 2) * step + 1e-9
        assert abs(ours - fine) <= allowed, (name, ours, fine, step)
    # Re-orientation takes T_rd from the detection exactly, at any step.
    assert timeline["receiver_pointed"] - timeline["receiver_hit"] == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize("step", STEPS)
def test_the_camera_warns_exactly_when_the_step_exceeds_its_max_step(timelines, step):
    _, stderr = timelines[step]
    warnings = [line for line in stderr.splitlines() if "is longer than max_step" in line]
    max_step = MAX_STEP
    if step > max_step:
        # Once per camera instance: c12 and c21.
        assert sorted(w.split("'")[1] for w in warnings) == ["c12", "c21"], stderr
        for w in warnings:
            # Numbers as the FMU sees them: t_(k+1) - t_k, and half the window `run` configured.
            said_step = float(w.split("communication step ")[1].split(" s ")[0])
            said_max = float(w.split("max_step ")[1].split(" s")[0])
            assert said_step == pytest.approx(step, rel=1e-9) and said_max == pytest.approx(max_step, rel=1e-9), w
    else:
        assert warnings == [], stderr


def test_an_fmpy_loop_at_50_ms_closes_the_link_as_our_master_does(timelines, tmp_path):
    """A master that is not ours (a Jacobi loop over fmpy's FMU2Slave, knowing nothing of the
    time tags but the connections) steps the system `run` configures for seed 1, written out
    with --write-system, at 50 ms: it re-points and closes the link at the same times."""
    system = tmp_path / "arm-seed1.ssp"
    subprocess.run([LISA_ACQ, "run", str(FMU_DIR / "arm.ssp"), "--write-system", str(system), "--trace",
                    str(tmp_path / "t.csv"), "--plot", str(tmp_path / "p.svg")], capture_output=True, text=True,
                   check=True)
    out = subprocess.run([sys.executable, str(ROOT / "tests" / "fmpy_system.py"), str(system), "0.05", "120"],
                         capture_output=True, text=True, check=True, timeout=600)
    theirs = json.loads(out.stdout.splitlines()[-1])
    ours, _ = timelines[0.05]
    assert theirs["established"] == pytest.approx(ours["established"], abs=1e-9), (theirs, ours)
    assert theirs["scanner_pointed"] == pytest.approx(ours["scanner_pointed"], abs=1e-9), (theirs, ours)


def test_the_step_study_writes_its_report(tmp_path):
    """`lisa-acq steps` at the smallest sizes: every step and algorithm in the tables, the plot."""
    subprocess.run([LISA_ACQ, "steps", "--out", str(tmp_path), "--campaigns", str(tmp_path / "c"), "--arm-runs", "1",
                    "--open-arm-runs", "1", "--constellation-runs", "1", "--scan-runs", "3"], capture_output=True, text=True, check=True,
                   timeout=900)
    report = (tmp_path / "step-size.md").read_text()
    data = json.loads((tmp_path / "step-size.json").read_text())
    assert len(data["sequences"]) == 2 * 4 * 8 and len(data["scans"]) >= 2 * 12
    for ms in ["1", "2.5", "5", "10", "20", "50", "100", "200"]:
        assert f"| arm | {ms} |" in report and f"| constellation | {ms} |" in report, ms
    assert "(the camera's own)" in report
    assert (tmp_path / "step-size.svg").read_text().startswith("<svg")
    # At the systems' own step every acquisition closes.
    own = [p for p in data["sequences"] if p["step"] == 0.0025]
    assert all(p["established"]["successes"] == p["established"]["trials"] for p in own), own
    # The containers at a system simulator's steps, up to 10 s: the system's answer, run by run.
    hosted = data["hosted"]
    assert sorted({p["host_step"] for p in hosted}) == [0.01, 0.05, 0.1, 0.2, 1.0, 10.0] and len(hosted) == 12
    assert all(p["identical"] and p["established"]["successes"] == p["established"]["trials"] for p in hosted), hosted
    assert "## The containers at a system simulator's step" in report
    # The open arm, its attitudes from AttitudeControl FMUs the host steps at 100 ms.
    open_arm = data["open_arm"]
    assert open_arm["host_step"] == 0.1 and open_arm["p_fail"]["trials"] == 1, open_arm
    assert open_arm["p_fail"]["successes"] == 0 and open_arm["p_fail_system"]["successes"] == 0, open_arm
    # The single scan's container at the same host steps, at the speed where the camera's own step
    # is the container's inner one: the system's records there, run by run, so its P_fail.
    scans = data["hosted_scans"]
    assert [p["host_step"] for p in scans] == [0.01, 0.05, 0.1, 0.2, 1.0, 10.0], scans
    (own,) = [p for p in data["scans"] if p["camera_step"] and not p["input_derivatives"]
              and p["speed"] == scans[0]["speed"] and p["step"] == 0.0025]
    for p in scans:
        assert p["p_fail"]["trials"] > 0 and p["p_fail"] == p["p_fail_system"] == own["p_fail"], (p, own)
        assert p["identical"], p
    assert "| host step [ms] | SingleScan.fmu: P_fail |" in report
