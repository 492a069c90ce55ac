"""The Python package `lisa_acq` (python/, installed by tests/run with `pip install ./python`), used
as a notebook would: the FMUs and systems it carries, the master, the complete acquisition and the
analytical models against the CLI, and campaigns, local and on real Dask scheduler and worker
processes, bit-identical to `lisa-acq mc` whatever the workers, the shards, a worker killed or
the client gone."""

import csv
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
import zipfile

from fmpy import read_model_description
from fmpy.validation import validate_fmu
import numpy as np
import pandas
import pytest
from distributed import Client, LocalCluster

import lisa_acq
from conftest import FMU_DIR, LISA_ACQ, MODELS, ROOT, fmu_path
from elf_floor import beyond_floor
from test_fmi3_import import features3  # noqa: F401 (a fixture)

URAD = lisa_acq.URAD


def cli(*args):
    return subprocess.run([LISA_ACQ, *map(str, args)], check=True, capture_output=True, text=True).stdout


def records_equal(a, b):
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k], equal_nan=k == "time") for k in a)


def result_lines(path):
    """The run lines of a results file, by run: each run once."""
    lines = path.read_text().splitlines()[1:]
    runs = [json.loads(line)["run"] for line in lines]
    assert len(runs) == len(set(runs)), "a run recorded twice"
    return dict(zip(runs, lines))


@pytest.fixture(scope="module")
def client():
    """A real scheduler and two worker processes of one thread each."""
    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=":0") as cluster:
        with Client(cluster) as c:
            yield c


# The files the package carries.

@pytest.mark.parametrize("model", MODELS)
def test_the_package_carries_the_fmus_fmpy_validates_built_to_the_floor(model):
    path = lisa_acq.fmu_path(model)
    assert path.is_file() and path.suffix == ".fmu"
    assert validate_fmu(str(path)) == []
    with zipfile.ZipFile(path) as z, zipfile.ZipFile(FMU_DIR / f"{model}.fmu") as packaged:
        binary = z.read(f"binaries/linux64/{model}.so")
        assert beyond_floor(binary) == []
        # The same FMU as `lisa-acq package` makes.
        assert binary == packaged.read(f"binaries/linux64/{model}.so")
        assert z.read("modelDescription.xml") == packaged.read("modelDescription.xml")


def test_the_package_carries_the_systems_and_names_what_it_lacks():
    for name in ("arm", "constellation", "single_scan"):
        with zipfile.ZipFile(lisa_acq.system_path(name)) as z:
            assert "SystemStructure.ssd" in z.namelist()
    with pytest.raises(ValueError, match="carries AttitudeControl, IfpMirror"):
        lisa_acq.fmu_path("Camera")
    with pytest.raises(ValueError, match="carries arm, constellation, single_scan"):
        lisa_acq.system_path("ring")


# The master and the complete acquisition, against the CLI.

def test_simulate_gives_the_cli_s_trace(tmp_path):
    arm = lisa_acq.system_path("arm")
    cli("simulate", arm, "--stop", 3, "--trace", tmp_path / "t.csv")
    with open(tmp_path / "t.csv", newline="") as f:
        header, *rows = list(csv.reader(f))
    expected = dict(zip(header, zip(*rows)))
    trace = lisa_acq.simulate(arm, stop=3.0, frame=False)
    assert isinstance(trace, dict) and list(trace) == header
    for name, column in trace.items():
        assert np.array_equal(np.asarray(column, dtype=float), [float(x) for x in expected[name]]), name
    frame = lisa_acq.simulate(arm, stop=3.0, frame=True)
    assert isinstance(frame, pandas.DataFrame) and frame.attrs["lisa_acq"]["ended"] == "stop time reached"
    assert frame.equals(pandas.DataFrame(trace))


def test_simulate_of_an_fmi3_fmu_gives_every_type_as_the_cli_does(features3, tmp_path):
    # Python's int reaches UInt64, its bytes are Binary; the trace gives them back as int and bytes.
    given = {"Features3.u_uint64": 2**64 - 1, "Features3.u_binary": b"\x0a\xff", "Features3.u_int8": -100}
    trace = lisa_acq.simulate(str(features3), stop=1.0, step=0.25, set=given, frame=False)
    cli("simulate", features3, "--stop", 1, "--step", 0.25, "--trace", tmp_path / "t.csv",
        "--set", f"Features3.u_uint64={2**64 - 1}", "--set", "Features3.u_binary=0aff", "--set", "Features3.u_int8=-100")
    with open(tmp_path / "t.csv", newline="") as f:
        header, *rows = list(csv.reader(f))
    assert list(trace) == header
    for name, texts in zip(header, zip(*rows)):
        values = list(trace[name])
        if name == "Features3.y_binary":
            assert all(isinstance(b, bytes) for b in values) and [b.hex() for b in values] == list(texts)
        elif name in ("Features3.y_uint64", "Features3.y_int64", "Features3.y_enumeration"):
            assert values == [int(t) for t in texts], name  # exact, beyond a float's 53 bits
        elif name == "Features3.y_string":
            assert values == list(texts)
        elif name == "Features3.y_float32":  # the shortest text of the f32, widened exactly
            assert values == [float(np.float32(t)) for t in texts], name
        else:
            assert np.array_equal(np.asarray(values, dtype=float), [float(t) for t in texts]), name
    with pytest.raises(lisa_acq.OptionError, match="u_uint8"):
        lisa_acq.simulate(str(features3), stop=1.0, step=0.25, set={"Features3.u_uint8": 256})


def test_simulate_sets_stops_and_refuses_what_the_fmu_lacks():
    mirror = lisa_acq.fmu_path("IfpMirror")
    t = lisa_acq.simulate(mirror, stop=600.0, step=0.5, set={"IfpMirror.scan_speed": 200 * URAD},
                          stop_when="IfpMirror.scan_complete", frame=False)
    assert t["IfpMirror.scan_complete"][-1] and not t["IfpMirror.scan_complete"][:-1].any()
    assert t["time"][-1] < 600.0
    with pytest.raises(lisa_acq.Error, match="scan_sped"):
        lisa_acq.simulate(mirror, stop=1.0, step=0.1, set={"IfpMirror.scan_sped": 1e-6})
    with pytest.raises(lisa_acq.Error, match="IfpMirror has no variable 'nothing'"):
        lisa_acq.simulate(mirror, stop=1.0, step=0.1, stop_when=["IfpMirror.scan_complete", "IfpMirror.nothing"])


def test_the_package_carries_both_standards():
    for name in ("AttitudeControl", "IfpMirror", "FarFieldLink", "AcquisitionCamera"):
        two, three = lisa_acq.fmu_path(name), lisa_acq.fmu_path(name, fmi_version=3)
        assert (read_model_description(str(two)).fmiVersion, read_model_description(str(three)).fmiVersion) == \
            ("2.0", "3.0")
        assert three.read_bytes() == fmu_path(name, 3).read_bytes()
    assert lisa_acq.system_path("arm", fmi_version=3).read_bytes() == (ROOT / "target" / "fmu3" / "arm.ssp").read_bytes()
    with pytest.raises(lisa_acq.OptionError, match="fmi_version 4: the package carries FMI 2 and 3"):
        lisa_acq.fmu_path("IfpMirror", fmi_version=4)


def test_each_failure_raises_the_class_named_after_what_failed(tmp_path):
    classes = [lisa_acq.FmuError, lisa_acq.SystemFileError, lisa_acq.OptionError, lisa_acq.ResultsError,
               lisa_acq.SimulationError, lisa_acq.FileError]
    assert all(issubclass(c, lisa_acq.Error) and c is not lisa_acq.Error for c in classes)
    assert issubclass(lisa_acq.OptionError, ValueError) and issubclass(lisa_acq.FileError, OSError)
    assert not any(c.__name__ in dir(__builtins__) for c in classes + [lisa_acq.Error])
    mirror = lisa_acq.fmu_path("IfpMirror")
    not_an_fmu = tmp_path / "x.fmu"
    not_an_fmu.write_bytes(b"hello")
    with pytest.raises(lisa_acq.FmuError, match="x.fmu is not a zip archive"):
        lisa_acq.simulate(not_an_fmu, stop=1.0, step=0.1)
    broken = tmp_path / "broken.ssd"
    broken.write_text("<ssd:SystemStructureDescription")
    with pytest.raises(lisa_acq.SystemFileError, match="broken.ssd is not a readable SSP 1.0 file"):
        lisa_acq.simulate(broken, stop=1.0, step=0.1)
    with pytest.raises(lisa_acq.OptionError, match="IfpMirror has no variable 'scan_sped'"):
        lisa_acq.simulate(mirror, stop=1.0, step=0.1, set={"IfpMirror.scan_sped": 1e-6})
    with pytest.raises(lisa_acq.SimulationError, match="step size 1 s is longer than the simulated interval"):
        lisa_acq.simulate(mirror, stop=0.5, step=1.0)
    path = tmp_path / "r.jsonl"
    lisa_acq.campaign("hsm", runs=10, seed=1, results=path)
    with pytest.raises(lisa_acq.ResultsError, match="holds the results of another campaign"):
        lisa_acq.campaign("hsm", runs=10, seed=2, results=path)


def test_run_gives_the_cli_s_acquisition(tmp_path):
    cli("run", lisa_acq.system_path("arm"), "--seed", 3, "--summary", tmp_path / "s.json",
        "--trace", tmp_path / "t.csv", "--plot", tmp_path / "p.svg")
    expected = json.loads((tmp_path / "s.json").read_text())
    a = lisa_acq.run("arm", seed=3, plot=tmp_path / "python.svg")
    assert (tmp_path / "python.svg").read_text() == (tmp_path / "p.svg").read_text()
    assert (a.system, a.seed, a.light_time, a.reorient_time) == (
        expected["system"], 3, expected["light_time"], expected["reorient_time"])
    assert len(a.arms) == 1
    arm, want = a.arms[0], expected["arms"][0]
    assert (arm.scanner, arm.waiter, arm.timeline) == (want["scanner"], want["waiter"], want["timeline"])
    assert np.array_equal(arm.receiver, want["receiver"])
    assert a.established == arm.timeline["established"] and a.established <= a.end
    assert list(a.track_widths) and all(2 * URAD < d < 10 * URAD for d in a.track_widths.values())


# The analytical models, against `lisa-acq analytic`.

def printed(text, label):
    """The numbers on the line of `lisa-acq analytic` that starts with `label`."""
    line = next(line for line in text.splitlines() if line.strip().startswith(label))
    return [float(x) for x in re.findall(r"-?\d+\.\d+", line[len(label) + 2:])]


@pytest.mark.parametrize("controller, speed", [("low", 6.0), ("mid", 30.0), ("low", 200.0)])
def test_the_analytical_models_give_the_cli_s_numbers(controller, speed):
    text = cli("analytic", "--controller", controller, "--speed", speed)
    a = lisa_acq.analytic.analyse(controller, speed * URAD)
    for label, value, scale, digits in [
        ("radius of detection R_d", a["rd"], 1 / URAD, 3),
        ("track width D_t", a["track_width"], 1 / URAD, 3),
        ("P_fail, two tracks", a["p_fail_two_track"], 100, 4),
        ("P_fail, N = 3", a["p_fail"], 100, 4),
        ("T_1s", a["t_1s"], 1, 3),
        ("T_ms (Eq. multi_scan)", a["t_ms"], 1, 3),
        ("T_1arm", a["t_one_arm"], 1, 3),
    ]:
        assert printed(text, label)[-1] == round(value * scale, digits), label
    d_opt, p_opt, t_opt = a["optimum"]
    assert printed(text, "optimum:") == [round(d_opt / URAD, 3), round(100 * p_opt, 3), round(t_opt, 3)]
    r = a["regime"]
    assert printed(text, "gamma_-")[:2] == [round(r["gamma_minus"] / URAD, 3), round(r["gamma_plus"] / URAD, 3)]
    assert printed(text, "T_3arm")[0] == round(a["t_arms"], 3)

    # The functions one by one give the configuration's numbers.
    an = lisa_acq.analytic
    d, rd, sigma_n = a["track_width"], a["rd"], a["sigma_n"]
    assert an.radius_of_detection(speed * URAD) == rd
    assert an.p_fail(d, rd, sigma_n) == a["p_fail"]
    assert an.p_fail_two_track(d, rd, sigma_n) == a["p_fail_two_track"]
    assert abs(an.track_width(rd, sigma_n) - d) < 1e-12 * URAD
    assert an.single_scan_time(d, speed * URAD) == a["t_1s"]
    assert an.scan_region_time(d, speed * URAD) == a["t_uc"]
    assert an.multi_scan_time(a["t_1s"], a["p_fail"]) == a["t_ms"]
    assert an.optimum(rd, sigma_n, speed * URAD) == tuple(a["optimum"])
    assert an.gamma_minus(rd, r["tau_half"]) == r["gamma_minus"]
    assert an.gamma_plus(r["tau_0"]) == r["gamma_plus"]
    assert an.regime(speed * URAD, r["gamma_minus"], r["gamma_plus"]) == r["regime"]
    assert a["t_const"] + an.parallel_search_time(3, a["t_1s"]) == a["t_arms"]


def test_the_analytical_functions_take_arrays():
    an = lisa_acq.analytic
    widths = np.array([3.0, 4.0, 5.0]) * URAD
    p = an.p_fail(widths, 2.7 * URAD, 1.4 * URAD)
    assert p.shape == (3,) and np.all(np.diff(p) > 0)
    assert p[1] == an.p_fail(4.0 * URAD, 2.7 * URAD, 1.4 * URAD)
    assert np.isnan(an.track_width(2.7 * URAD, 1.4 * URAD, p_fail=1.5))


# Campaigns.

def test_a_local_campaign_is_the_cli_s_and_either_resumes_the_other(tmp_path):
    ours, theirs = tmp_path / "python.jsonl", tmp_path / "cli.jsonl"
    c = lisa_acq.campaign("hsm", speed=30 * URAD, runs=3000, seed=5, results=ours, threads=2, frame=False)
    out = cli("mc", "hsm", "--speed", 30, "--runs", 3000, "--seed", 5, "--results", theirs, "--threads", 1)
    assert result_lines(ours) == result_lines(theirs)
    assert f"{c.misses} misses of {c.inside} receivers" in out
    assert f"P_fail {100 * c.p_fail:.4f} % [{100 * c.interval[0]:.4f}, {100 * c.interval[1]:.4f}]" in out
    assert c.computed == c.runs == 3000 and c.outside == c.runs - c.inside
    assert list(c.records["run"]) == list(range(3000))
    assert c.misses == int((c.records["inside"] & ~c.records["detected"]).sum())
    # The CLI's file resumed by Python computes nothing, and the other way round.
    again = lisa_acq.campaign("hsm", speed=30 * URAD, runs=3000, seed=5, results=theirs, frame=False)
    assert again.computed == 0 and records_equal(again.records, c.records)
    before = ours.read_text()
    cli("mc", "hsm", "--speed", 30, "--runs", 3000, "--seed", 5, "--results", ours)
    assert ours.read_text() == before


def test_an_exact_campaign_started_in_python_resumes_in_the_cli_with_the_system_it_names(tmp_path):
    path = tmp_path / "exact.jsonl"
    first = lisa_acq.campaign("exact", speed=200 * URAD, jitter="none", runs=2, seed=3, results=path, frame=False)
    assert first.computed == 2
    run = subprocess.run([LISA_ACQ, "mc", "exact", "--speed", "200", "--jitter", "none", "--runs", "4", "--seed", "3",
                          "--results", str(path)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "(the one " in run.stderr and "single_scan.ssp" in run.stderr, run.stderr
    assert len(result_lines(path)) == 4


def test_the_cli_and_python_name_a_campaign_s_default_results_file_alike():
    from lisa_acq import _native

    name = _native.results_name("exact", "mid", 30.0, None, "platform", 16, 1, True)
    assert name == "exact-cmid-g30-dauto-jplatform-n16-s1-base.jsonl"
    default = ROOT / "target" / "mc" / _native.results_name("hsm", "low", 200.0, None, "platform", 3, 77, False)
    default.unlink(missing_ok=True)
    cli("mc", "hsm", "--runs", 3, "--speed", 200, "--seed", 77)
    assert default.is_file()


# Python's own Ctrl-C handler, installed whatever the test runner left: a shell running it in the
# background passes SIGINT on ignored, and Python then installs none.
INTERRUPTED = """
import os, signal, sys, threading
import lisa_acq
signal.signal(signal.SIGINT, signal.default_int_handler)
threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
try:
    lisa_acq.campaign("hsm", runs=int(sys.argv[2]), seed=2, results=sys.argv[1], threads=2)
except KeyboardInterrupt:
    print("interrupted")
"""


def test_an_interrupted_local_campaign_stops_keeps_its_runs_and_resumes(tmp_path):
    runs, path = 60_000, tmp_path / "r.jsonl"
    out = subprocess.run([sys.executable, "-c", INTERRUPTED, str(path), str(runs)], check=True, capture_output=True,
                         text=True, timeout=60).stdout
    assert out.strip() == "interrupted"
    kept = result_lines(path)
    assert 0 < len(kept) < runs
    resumed = lisa_acq.campaign("hsm", runs=runs, seed=2, results=path, frame=False)
    assert resumed.computed == runs - len(kept)
    assert records_equal(resumed.records, lisa_acq.campaign("hsm", runs=runs, seed=2, frame=False).records)


def test_a_campaign_refuses_what_it_cannot_run(tmp_path):
    with pytest.raises(lisa_acq.OptionError, match="model 'sphere': expected 'hsm'"):
        lisa_acq.campaign("sphere")
    with pytest.raises(ValueError, match="controller 'high': expected 'low' \\(the 50 mHz design\\), 'mid'"):
        lisa_acq.campaign("hsm", controller="high")
    with pytest.raises(lisa_acq.Error, match="hsm-camera runs the platform jitter only"):
        lisa_acq.campaign("hsm-camera", jitter="none", runs=10)
    path = tmp_path / "r.jsonl"
    lisa_acq.campaign("hsm", runs=10, seed=1, results=path)
    with pytest.raises(lisa_acq.Error, match="holds the results of another campaign"):
        lisa_acq.campaign("hsm", runs=10, seed=2, results=path)


@pytest.mark.parametrize("kwargs, message", [
    ({"track_width": -1e-6}, "track_width: -1 urad lies outside [0.001, 1000] urad"),
    ({"track_width": float("nan")}, "track_width: NaN urad"),
    ({"sigma_uc": 0.0}, "sigma_uc: 0 urad lies outside [0.01, 10000] urad"),
    ({"confidence": -1.0}, "confidence: -1 lies outside [0.1, 10]"),
    ({"speed": 0.0, "track_width": 5e-6}, "speed: 0 urad/s lies outside [0.01, 100000] urad/s"),
    ({"runs": 0}, "runs: 0 is not an integer from 1"),
    ({"runs": -1}, "runs: -1 is not an integer from 1"),
    ({"runs": 10**12}, "runs: 1000000000000 is not between 1 and 100000000"),
    ({"seed": -1}, "seed: -1 is not an integer from 0"),
    ({"threads": 10**6}, "threads: 1000000 is not between 1 and 1024"),
    ({"shard_size": 0}, "shard_size: 0 is not an integer from 1"),
    ({"shard_size": -1}, "shard_size: -1 is not an integer from 1"),
])
def test_python_refuses_the_campaign_options_the_cli_refuses_naming_them(kwargs, message):
    with pytest.raises(ValueError) as e:
        lisa_acq.campaign("hsm", **kwargs)
    assert message in str(e.value), str(e.value)


def test_python_m_lisa_acq_refuses_a_bad_count_before_starting_a_cluster():
    run = subprocess.run([sys.executable, "-m", "lisa_acq", "mc", "exact", "--runs", "-5"], capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 2, run.stderr
    assert "runs: -5 is not an integer from 1" in run.stderr and "Traceback" not in run.stderr, run.stderr


def test_run_refuses_an_unknown_algorithm():
    with pytest.raises(ValueError, match="algorithm 'x': expected 'jacobi' or 'gauss-seidel'"):
        lisa_acq.run("arm", algorithm="x")


@pytest.mark.parametrize("shard_size", [None, 333])
def test_dask_gives_the_local_numbers_for_the_hsm(client, shard_size):
    local = lisa_acq.campaign("hsm", runs=12_000, seed=3, threads=2, frame=False)
    dask = lisa_acq.campaign("hsm", runs=12_000, seed=3, client=client, shard_size=shard_size, frame=False)
    assert records_equal(dask.records, local.records)
    assert (dask.p_fail, dask.interval, dask.mean_time) == (local.p_fail, local.interval, local.mean_time)
    assert dask.computed == 12_000


def test_dask_gives_the_local_numbers_for_the_exact_model(client, tmp_path):
    options = dict(model="exact", controller="mid", speed=30 * URAD, runs=240, seed=8, frame=False)
    local = lisa_acq.campaign(**options, threads=2)
    dask = lisa_acq.campaign(**options, client=client, shard_size=25, results=tmp_path / "r.jsonl")
    assert records_equal(dask.records, local.records) and dask.p_fail == local.p_fail
    assert local.records["detected"].sum() > 200
    # The file is the CLI's: `lisa-acq mc` finds every run done.
    out = cli("mc", "exact", "--controller", "mid", "--speed", 30, "--runs", 240, "--seed", 8,
              "--results", tmp_path / "r.jsonl", "--system", lisa_acq.system_path("single_scan"))
    assert f"{dask.misses} misses of {dask.inside} receivers" in out


def wait_for_lines(path, n, timeout=60.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if path.exists() and path.read_text().count("\n") > n:
            return
        time.sleep(0.005)
    raise AssertionError(f"{path} did not reach {n} runs")


def test_a_worker_killed_mid_campaign_loses_and_duplicates_nothing(tmp_path):
    runs, path = 60_000, tmp_path / "r.jsonl"
    local = lisa_acq.campaign("hsm", runs=runs, seed=4, threads=2, frame=False)
    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=":0") as cluster:
        with Client(cluster) as client:
            victim = next(iter(client.run(os.getpid).values()))
            killed = {}

            def kill():
                wait_for_lines(path, runs // 10)
                killed["lines"] = path.read_text().count("\n") - 1
                os.kill(victim, signal.SIGKILL)

            killer = threading.Thread(target=kill)
            killer.start()
            dask = lisa_acq.campaign("hsm", runs=runs, seed=4, client=client, shard_size=500, results=path,
                                     frame=False)
            killer.join()
            assert victim not in client.run(os.getpid).values()
    assert killed["lines"] < runs, "the worker was killed after the campaign had finished"
    assert records_equal(dask.records, local.records)
    assert sorted(result_lines(path)) == list(range(runs))


def test_a_campaign_whose_client_dies_resumes_in_the_cli_without_recomputing(client, tmp_path):
    runs, path = 60_000, tmp_path / "r.jsonl"
    address = client.scheduler.address
    started = subprocess.Popen([sys.executable, "-m", "lisa_acq", "mc", "hsm", "--runs", str(runs), "--seed", "6",
                                "--scheduler", address, "--shard-size", "500", "--results", str(path)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    wait_for_lines(path, runs // 10)
    started.send_signal(signal.SIGKILL)
    started.wait()
    kept = result_lines(path)
    assert 0 < len(kept) < runs
    # lisa-acq mc completes it, computing only what is missing; Python then finds every run.
    cli("mc", "hsm", "--runs", runs, "--seed", 6, "--results", path)
    done = result_lines(path)
    assert sorted(done) == list(range(runs)) and all(done[k] == line for k, line in kept.items())
    again = lisa_acq.campaign("hsm", runs=runs, seed=6, results=path, client=client, frame=False)
    assert again.computed == 0
    assert records_equal(again.records, lisa_acq.campaign("hsm", runs=runs, seed=6, frame=False).records)


def test_python_m_lisa_acq_mc_prints_the_cli_s_campaign(tmp_path):
    out = subprocess.run([sys.executable, "-m", "lisa_acq", "mc", "hsm", "--speed", "30", "--runs", "2000",
                          "--workers", "2", "--results", str(tmp_path / "py.jsonl")],
                         check=True, capture_output=True, text=True).stdout
    theirs = cli("mc", "hsm", "--speed", 30, "--runs", 2000, "--results", tmp_path / "cli.jsonl")
    p_fail = next(line for line in theirs.splitlines() if "P_fail" in line and "Clopper" in line)
    assert p_fail in out, out
    assert "2000 runs computed" in out and "on a LocalCluster of 2 workers" in out


def readme_python_example():
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Python"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_readme_s_python_example_runs_as_written(tmp_path):
    out = subprocess.run([sys.executable, "-c", readme_python_example()], cwd=tmp_path, check=True,
                         capture_output=True, text=True, timeout=600).stdout
    assert "P_fail" in out


def test_the_package_carries_the_containers_and_makes_one_of_any_system(tmp_path):
    for name in ("Arm", "Constellation", "SingleScan"):
        for version in (2, 3):
            assert validate_fmu(str(lisa_acq.fmu_path(name, fmi_version=version))) == []
    out = lisa_acq.container("arm", tmp_path / "Mine.fmu", model_identifier="Mine")
    assert validate_fmu(str(out)) == []
    assert read_model_description(str(out)).coSimulation.modelIdentifier == "Mine"
    hosted = lisa_acq.simulate(out, step=1.0, frame=False)
    system = lisa_acq.simulate(lisa_acq.system_path("arm"), trace_interval=300.0, frame=False)
    for name in ("m12.pointed_time", "m21.pointed_time"):
        assert hosted[f"Mine.{name}"][-1] == system[name][-1]
    with pytest.raises(lisa_acq.OptionError, match="fmi_version 4"):
        lisa_acq.container("arm", tmp_path / "x.fmu", fmi_version=4)
    with pytest.raises(lisa_acq.Error, match="nanoseconds"):
        lisa_acq.container("arm", tmp_path / "x.fmu", step=1e-12)
    assert not (tmp_path / "x.fmu").exists()

