"""The same SSP systems in three masters: lisa-acq, libcosim (libcosimpy) and Ecos (ecospy),
compared output by output.

What the three read differently, and how the comparison deals with it:

- Parameter sets. lisa-acq and libcosim apply every ParameterBinding of a component, whatever
  its ParameterSet is called (SSP 1.0 gives the name no role in choosing); Ecos applies only the
  sets whose name is given to its init. Our systems once named each set after its component, so
  Ecos applied none: the waiter's `role` stayed 0 (m21.scanning was 1 at t = 0 there), seeds and
  directions kept their defaults (c21.signal_e differed in single_scan). Every set now carries
  one name (`studies::systems::PARAMETER_SET`), and Ecos is started with init(parameter_set=that name).
- Time. lisa-acq and libcosim keep time in integer nanoseconds (t_k = k h exactly); Ecos adds h
  to a floating-point time, so at the files' 2.5 ms its communication points drift from k h
  (about 7e-12 s after 40 s) and an event timed to land on a grid point (a re-pointing) is seen
  one step later there. At h = 2^-9 s every sum is exact and all three give the FMUs the same
  points, so the traces must be equal to the last bit.
- Reading. All three are Jacobi masters. lisa-acq and libcosim read a point's outputs as the
  step left them; Ecos sets the inputs for the next step first and then reads, so outputs with
  direct feedthrough (IfpMirror.point from the attitude, FarFieldLink.spot and offset from the
  pointing) show the new inputs. lisa-acq's --trace-after-inputs reads the Ecos way without
  changing what the FMUs receive, so it is compared with Ecos, the default trace with libcosim.
"""

import csv
import subprocess
import sys

import numpy as np
import pytest

from conftest import FMU_DIR, LISA_ACQ, ROOT, SystemFile

BINARY_STEP = 2.0**-9  # 1.953125 ms, a whole number of nanoseconds and exact in binary
SYSTEMS = {"arm": 40.0, "single_scan": 20.0}  # stop times [s]; both see detections before them


def read_trace(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def lisa_acq(system, stop, tmp_path, *extra):
    path = tmp_path / f"lisa{'-'.join(extra)}.csv"
    subprocess.run([LISA_ACQ, "simulate", str(FMU_DIR / f"{system}.ssp"), "--stop", str(stop), "--trace", str(path),
                    *extra], capture_output=True, text=True, check=True)
    header, rows = read_trace(path)
    return header, rows[1:]  # the other masters trace from the first step on


def other(script, tag, tmp_path, *args):
    path = tmp_path / f"{tag}.csv"
    run = subprocess.run([sys.executable, str(ROOT / "tests" / script), *args[:2], str(path), *args[2:]],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0 and tag.upper() in run.stdout, run.stdout + run.stderr
    assert "error" not in run.stderr.lower(), run.stderr
    return read_trace(path)


def libcosim(system, steps, tmp_path, step=None):
    args = [str(FMU_DIR / f"{system}.ssp"), str(steps)] + ([str(round(step * 1e9))] if step else [])
    return other("cosim_trace.py", "libcosim", tmp_path, *args)


def ecos(system, steps, step, tmp_path):
    return other("ecos_trace.py", "ecos", tmp_path, str(FMU_DIR / f"{system}.ssp"), str(steps), repr(step),
                 SystemFile(system).parameter_set)


def assert_equal_traces(ours, theirs, who):
    (header, a), (their_header, b) = ours, theirs
    assert set(their_header) == set(header), who
    assert a.shape == b.shape, (who, a.shape, b.shape)
    columns = {name: i for i, name in enumerate(header)}
    for j, name in enumerate(their_header):
        x, y = a[:, columns[name]], b[:, j]
        first = np.flatnonzero(x != y)
        assert first.size == 0, f"{who}: {name} first differs at t = {a[first[0], 0]}: {x[first[0]]!r} vs {y[first[0]]!r}"


@pytest.mark.parametrize("system", SYSTEMS)
def test_libcosim_gives_the_same_trace_at_the_files_step(system, tmp_path):
    ours = lisa_acq(system, SYSTEMS[system], tmp_path)
    assert_equal_traces(ours, libcosim(system, len(ours[1]), tmp_path), f"libcosim, {system}")


@pytest.mark.parametrize("system", SYSTEMS)
def test_three_masters_give_the_same_trace_at_a_binary_step(system, tmp_path):
    stop, step = SYSTEMS[system], ["--step", repr(BINARY_STEP)]
    steps = round(stop / BINARY_STEP)
    as_left = lisa_acq(system, stop, tmp_path, *step)
    after_inputs = lisa_acq(system, stop, tmp_path, *step, "--trace-after-inputs")
    assert len(as_left[1]) == steps
    assert_equal_traces(as_left, libcosim(system, steps, tmp_path, BINARY_STEP), f"libcosim, {system}")
    assert_equal_traces(after_inputs, ecos(system, steps, BINARY_STEP, tmp_path), f"Ecos, {system}")
    # The systems' parameters took effect: the waiter waits, and the receiver was found.
    header, rows = as_left
    column = {name: i for i, name in enumerate(header)}
    assert rows[:, column["c21.detected"]].max() == 1.0
    if "m21.scanning" in column:
        assert rows[0, column["m21.scanning"]] == 0.0
    # Reading after the inputs changes only outputs with direct feedthrough, never the dynamics.
    for name in ["c21.detection_time", "c21.signal_e", "a1.att_x"]:
        assert np.array_equal(rows[:, column[name]], after_inputs[1][:, after_inputs[0].index(name)]), name


def test_ecos_at_the_files_step_drifts_in_time_but_sees_the_same_acquisition(tmp_path):
    system, stop, step = "arm", SYSTEMS["arm"], SystemFile("arm").step
    header, ours = lisa_acq(system, stop, tmp_path, "--trace-after-inputs")
    their_header, theirs = ecos(system, len(ours), step, tmp_path)
    drift = np.abs(theirs[:, 0] - ours[:, 0])
    assert 0 < drift.max() < 1e-10, drift.max()
    for name in ["c12.detection_time", "c21.detection_time", "m12.pointed_time", "m21.pointed_time"]:
        a, b = ours[-1, header.index(name)], theirs[-1, their_header.index(name)]
        assert a > 0 and abs(a - b) <= step + 1e-9, (name, a, b)
