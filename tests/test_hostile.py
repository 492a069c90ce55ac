"""Deliberately bad input, as a security-minded user of FMI tools would try it: systems that reach
outside themselves, FMU states from elsewhere, values that would never return, interrupted runs,
archives that lie about their sizes. Each case must be refused cleanly (an error naming what was
wrong) or work; none may crash, hang, leak files or read what it should not.

Calls that crashed or hung the host before run in a child process with a timeout, so that a
regression fails one test instead of the whole session."""

import math
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
import zipfile

import pytest

from conftest import FMU_DIR, FOREIGN, MODELS, fmu_path
from test_import import LISA_ACQ, integrator, lisa_acq, system  # noqa: F401 (fixture)


def child(code, timeout=60):
    """Runs `code` in a fresh Python; returns the completed process (a crash is a signal)."""
    prelude = "import sys; sys.path.insert(0, %r)\n" % os.path.dirname(__file__)
    return subprocess.run([sys.executable, "-c", prelude + textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=timeout)


# --- Systems confined to their archive --------------------------------------------------------

@pytest.fixture
def marker(tmp_path, monkeypatch):
    """A file the foreign FMU's library constructor writes when the library is loaded."""
    path = tmp_path / "loaded.txt"
    monkeypatch.setenv("LISA_ACQ_TEST_LOADED", str(path))
    return path


def with_binding(path, source):
    text = path.read_text().replace(
        "</ssd:Connectors>",
        f'</ssd:Connectors><ssd:ParameterBindings><ssd:ParameterBinding source="{source}"/></ssd:ParameterBindings>',
        1,
    )
    path.write_text(text)
    return path


@pytest.mark.parametrize("source", ["/etc/passwd", "../outside.ssv", "resources/../../outside.ssv",
                                    "file:///etc/passwd", "resources/link.ssv"])
def test_a_parameter_file_outside_the_system_is_refused_unread(integrator, tmp_path, marker, source):
    sysdir = tmp_path / "sys"
    sysdir.mkdir()
    (tmp_path / "outside.ssv").write_text(
        '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" '
        'name="x"><ssv:Parameters><ssv:Parameter name="k"><ssv:Real value="99"/></ssv:Parameter></ssv:Parameters>'
        '</ssv:ParameterSet>')
    path = with_binding(system(sysdir, integrator), source)
    os.symlink(tmp_path / "outside.ssv", sysdir / "resources" / "link.ssv")
    run = lisa_acq("simulate", str(path), "--step", "0.1", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1, run.stderr
    assert f'ParameterBinding source="{source}" is refused' in run.stderr, run.stderr
    assert "root:" not in run.stderr and "99" not in run.stderr
    assert not marker.exists(), "no FMU code may run for a refused system"


@pytest.mark.parametrize("source", ["ABSOLUTE", "../Integrator.fmu", "resources/../../Integrator.fmu",
                                    "file:///tmp/Integrator.fmu"])
def test_a_component_source_outside_the_system_is_never_loaded(integrator, tmp_path, marker, source):
    sysdir = tmp_path / "sys"
    sysdir.mkdir()
    shutil.copy(integrator, tmp_path / "Integrator.fmu")
    source = str(tmp_path / "Integrator.fmu") if source == "ABSOLUTE" else source
    path = system(sysdir, integrator, source=source)
    run = lisa_acq("simulate", str(path), "--step", "0.1", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1
    assert f'Component source="{source}" is refused' in run.stderr, run.stderr
    assert not marker.exists()


def test_a_system_with_a_bad_connection_loads_no_library(integrator, tmp_path, marker):
    run = lisa_acq("simulate", str(system(tmp_path, integrator, dst="nowhere")), "--step", "0.1",
                   "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1 and "no component 'nowhere'" in run.stderr, run.stderr
    assert not marker.exists()
    run = lisa_acq("simulate", str(system(tmp_path, integrator)), "--step", "0.1", "--trace", str(tmp_path / "t.csv"),
                   "--set", "a.k=abc")
    assert run.returncode == 1 and "'abc' is not a Real" in run.stderr, run.stderr
    assert not marker.exists()
    run = lisa_acq("simulate", str(system(tmp_path, integrator)), "--step", "0.1", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 0, run.stderr
    assert marker.exists(), "the marker works: a good system does load the library"


def test_an_archive_missing_its_fmu_is_an_error_not_a_silent_substitute(tmp_path):
    arm = FMU_DIR / "arm.ssp"
    lacking = tmp_path / "arm.ssp"
    with zipfile.ZipFile(arm) as src, zipfile.ZipFile(lacking, "w") as dst:
        for item in src.infolist():
            if item.filename != "resources/IfpMirror.fmu":
                dst.writestr(item, src.read(item))
    run = lisa_acq("simulate", str(lacking), "--stop", "0.01", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1
    assert "FMU 'resources/IfpMirror.fmu' is not in the system" in run.stderr, run.stderr
    # Only when the user names a directory is it used, and the output says so.
    run = lisa_acq("simulate", str(lacking), "--stop", "0.01", "--trace", str(tmp_path / "t.csv"),
                   "--fmu-dir", str(FMU_DIR))
    assert run.returncode == 0, run.stderr
    assert f"using {FMU_DIR / 'IfpMirror.fmu'} from --fmu-dir" in run.stderr, run.stderr


# --- Archives ----------------------------------------------------------------------------------

def test_an_archive_that_lies_about_its_sizes_writes_no_more_than_it_claimed(tmp_path):
    """A zip bomb: 64 MiB of zeros whose headers claim 1 kB."""
    bomb = tmp_path / "bomb.fmu"
    with zipfile.ZipFile(bomb, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("modelDescription.xml", b"\0" * (64 << 20))
    data = bytearray(bomb.read_bytes())
    real, claimed = (64 << 20).to_bytes(4, "little"), (1000).to_bytes(4, "little")
    for signature, offset in [(b"PK\x03\x04", 22), (b"PK\x01\x02", 24)]:
        at = data.index(signature) + offset
        assert data[at:at + 4] == real
        data[at:at + 4] = claimed
    bomb.write_bytes(bytes(data))
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    run = subprocess.run([LISA_ACQ, "simulate", str(bomb), "--trace", str(tmp_path / "t.csv")], capture_output=True,
                         text=True, env={**os.environ, "TMPDIR": str(tmp)})
    assert run.returncode == 1
    assert "more than the 1000 bytes its header declares" in run.stderr, run.stderr
    assert list(tmp.iterdir()) == [], "the unpack directory is removed after the error"


def with_entries(source, target, entries):
    """`source` copied to `target` with `entries` (name to bytes) appended: a name it holds
    already is stored twice, as zipfile (with a warning) and other writers allow."""
    import warnings
    shutil.copy(source, target)
    with zipfile.ZipFile(target, "a") as z, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name, data in entries.items():
            z.writestr(name, data)
    return target


@pytest.mark.parametrize("archive, name, refused", [
    ("arm.ssp", "SystemStructure.ssd", "entry 'SystemStructure.ssd' is stored twice"),
    ("arm.ssp", "./SystemStructure.ssd", "entries 'SystemStructure.ssd' and './SystemStructure.ssd' are one file"),
    ("arm.ssp", "resources/IfpMirror.fmu", "entry 'resources/IfpMirror.fmu' is stored twice"),
    ("arm.ssp", "resources/a/../IfpMirror.fmu",
     "entries 'resources/IfpMirror.fmu' and 'resources/a/../IfpMirror.fmu' are one file"),
    ("IfpMirror.fmu", "modelDescription.xml", "entry 'modelDescription.xml' is stored twice"),
    ("IfpMirror.fmu", "./modelDescription.xml", "entries 'modelDescription.xml' and './modelDescription.xml' are one file"),
])
def test_an_archive_holding_one_file_twice_is_refused_naming_both(tmp_path, archive, name, refused):
    """Which of two entries of one path a reader takes is its own choice: one archive would be
    two systems (or two FMUs) to two tools."""
    path = with_entries(FMU_DIR / archive, tmp_path / archive, {name: b"<another/>"})
    run = lisa_acq("simulate", str(path), "--stop", "0.1", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1, run.stderr
    assert refused in run.stderr and "a reader may take either" in run.stderr, run.stderr
    assert "<another/>" not in run.stderr and not (tmp_path / "t.csv").exists()


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupted_run_leaves_no_unpacked_fmus_behind(tmp_path, sig):
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    p = subprocess.Popen([LISA_ACQ, "simulate", str(FMU_DIR / "constellation.ssp"), "--trace", str(tmp_path / "t.csv")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env={**os.environ, "TMPDIR": str(tmp)})
    deadline = time.monotonic() + 30
    while len(list(tmp.iterdir())) < 4 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert list(tmp.iterdir()), "the run unpacked its FMUs"
    time.sleep(0.3)
    p.send_signal(sig)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 130 and "interrupted" in err, err
    assert list(tmp.iterdir()) == []


# --- FMU states from elsewhere ------------------------------------------------------------------

# The FMU state functions and a Real setter of each standard, and the extra count FMI 3.0's takes.
ABI = {
    2: {"get": "fmi2GetFMUstate", "set": "fmi2SetFMUstate", "free": "fmi2FreeFMUstate", "set_real": "fmi2SetReal",
        "n_values": ""},
    3: {"get": "fmi3GetFMUState", "set": "fmi3SetFMUState", "free": "fmi3FreeFMUState", "set_real": "fmi3SetFloat64",
        "n_values": ", ctypes.c_size_t(1)"},
}

STATES = """
from conftest import Slave
import ctypes
a = Slave("AttitudeControl", fmi_version=%(version)d)
theirs = ctypes.c_void_p()
assert a.fmu.dll.%(get)s(a.fmu.component, ctypes.byref(theirs)) == 0
b = Slave("%(model)s", fmi_version=%(version)d)
dll, c = b.fmu.dll, b.fmu.component
results = {}
results["set foreign"] = dll.%(set)s(c, theirs)
b.fmu.reset(); b.initialize()
slot = ctypes.c_void_p(theirs.value)
results["get into foreign slot"] = dll.%(get)s(c, ctypes.byref(slot))
b.fmu.reset(); b.initialize()
junk = (ctypes.c_uint64 * 64)()
results["set junk"] = dll.%(set)s(c, ctypes.cast(junk, ctypes.c_void_p))
b.fmu.reset(); b.initialize()
results["free foreign"] = dll.%(free)s(c, ctypes.byref(ctypes.c_void_p(theirs.value)))
b.fmu.reset(); b.initialize()
mine = ctypes.c_void_p()
assert dll.%(get)s(c, ctypes.byref(mine)) == 0
stale = ctypes.c_void_p(mine.value)
assert dll.%(free)s(c, ctypes.byref(mine)) == 0
results["free stale copy"] = dll.%(free)s(c, ctypes.byref(stale))
b.fmu.reset(); b.initialize()
vr = (ctypes.c_uint * 1)(0)
val = (ctypes.c_double * 1)(0.0)
results["setReal nvr 2^40"] = dll.%(set_real)s(c, vr, ctypes.c_size_t(1 << 40), val%(n_values)s)
assert sum(junk) == 0
print(results)
"""


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("model", MODELS)
def test_states_and_counts_from_elsewhere_get_an_error_never_a_crash(model, version):
    run = child(STATES % {"model": model, "version": version, **ABI[version]})
    assert run.returncode == 0, run.stderr[-3000:]
    results = eval(run.stdout.strip().splitlines()[-1])
    assert all(status == 3 for status in results.values()), results


# --- Values whose cost has no bound ------------------------------------------------------------

HANG = """
from conftest import Slave
from fmpy.fmi1 import FMICallException
try:
    s = Slave(%r, start_time=%r, fmi_version=%r, **%r)
    s.step(%r)
    print("accepted")
except FMICallException as e:
    print("refused", e)
"""


@pytest.mark.parametrize("model, start, values", [
    ("AttitudeControl", 0.0, {"internal_rate": 1e12}),
    ("AttitudeControl", 0.0, {"str_rate": 1e12}),
    ("AcquisitionCamera", 0.0, {"integration_time": 1e-300}),
    ("AttitudeControl", 1e25, {}),
    ("AttitudeControl", -1e300, {}),
    ("AcquisitionCamera", 1e25, {}),
    ("AcquisitionCamera", 1e14, {}),
    ("IfpMirror", 0.0, {"mirror_jitter_rate": 1e12}),
    ("FarFieldLink", 0.0, {"distance": 1e30}),
])
@pytest.mark.parametrize("version", [2, 3])
def test_values_that_would_never_return_are_refused(model, start, values, version):
    run = child(HANG % (model, start, version, values, 1.0), timeout=20)
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.strip().splitlines()[-1].startswith("refused"), run.stdout


def test_the_stop_time_of_the_master_is_the_one_the_fmus_get(tmp_path):
    run = lisa_acq("simulate", str(fmu_path("AttitudeControl")), "--stop", "200", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 0, run.stderr
    assert "to t = 200 s" in run.stdout, run.stdout


# --- Campaign results read back ----------------------------------------------------------------

def test_forged_and_damaged_campaign_lines_are_dropped_named_and_recomputed(tmp_path):
    results = tmp_path / "r.jsonl"
    args = ["mc", "hsm", "--runs", "200", "--speed", "200", "--results", str(results), "--threads", "2"]
    first = lisa_acq(*args)
    assert first.returncode == 0, first.stderr
    honest = first.stdout
    lines = results.read_bytes().split(b"\n")
    # A forged record for run 7 (its seed is not the campaign's), appended as the issue saw it,
    # a line made invalid UTF-8, and a record of a receiver the seed does not draw.
    import json
    forged = json.loads(lines[8])
    forged["seed"] += 1
    forged["record"]["detected"] = not forged["record"]["detected"]
    moved = json.loads(lines[20])
    moved["record"]["receiver"][0] += 1e-6
    lines[20] = json.dumps(moved).encode()
    lines[30] = lines[30][:10] + b"\xff\xfe" + lines[30][12:]
    results.write_bytes(b"\n".join(lines).rstrip(b"\n") + b"\n" + json.dumps(forged).encode() + b"\n")
    again = lisa_acq(*args)
    assert again.returncode == 0, again.stderr
    assert again.stdout == honest
    for n, why in [(21, "is not the record of the receiver seed"), (31, "not UTF-8"), (202, "carries seed")]:
        assert f"{results}:{n}: dropped" in again.stderr and why in again.stderr, again.stderr


def test_a_results_file_that_is_a_fifo_is_refused_naming_it_never_waited_on(tmp_path):
    fifo = tmp_path / "r.jsonl"
    os.mkfifo(fifo)
    run = subprocess.run([LISA_ACQ, "mc", "hsm", "--runs", "10", "--results", str(fifo)], capture_output=True,
                         text=True, timeout=60)
    assert run.returncode == 1 and f"--results {fifo}: is a FIFO, not a regular file" in run.stderr, run.stderr
    lock = tmp_path / "s.jsonl.lock"
    os.mkfifo(lock)
    run = subprocess.run([LISA_ACQ, "mc", "hsm", "--runs", "10", "--results", str(tmp_path / "s.jsonl")],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 1 and f"its lock file {lock} is a FIFO" in run.stderr, run.stderr
    # Python's campaign, in a child: a regression blocks instead of failing.
    run = child(f"""
        import lisa_acq
        try:
            lisa_acq.campaign("hsm", runs=10, results={str(fifo)!r}, threads=1)
        except lisa_acq.ResultsError as e:
            print("refused:", e)
        """, timeout=60)
    assert f"refused: results {fifo}: is a FIFO, not a regular file" in run.stdout, (run.stdout, run.stderr)
    assert all(p.is_fifo() for p in (fifo, lock)) and sorted(p.name for p in tmp_path.iterdir()) == [
        "r.jsonl", "s.jsonl.lock"]


# --- The command line --------------------------------------------------------------------------

@pytest.mark.parametrize("args, named", [
    ("jitter --duration 0", "--duration"),
    ("bench --rounds 0", "--rounds"),
    ("mc hsm --track-width 0", "--track-width"),
    ("mc hsm --runs 0", "--runs"),
    ("mc hsm --speed inf", "--speed"),
    ("mc hsm --threads 0", "--threads"),
    ("analytic --track-width 0", "--track-width"),
    ("analytic --arms 0", "--arms"),
    ("analytic --speed -3", "--speed"),
    ("rd --at NaN", "--at"),
    ("rd --sigma 0.7,-1", "--sigma"),
    ("reproduce --figure 99", "figure 99"),
    ("simulate {fmu}/arm.ssp --stop NaN --trace {tmp}/t.csv", "--stop"),
    ("simulate {fmu}/arm.ssp --stop -1 --trace {tmp}/t.csv", "stop time -1 s"),
    ("simulate {fmu}/arm.ssp --step 1e9 --trace {tmp}/t.csv", "step size 1000000000 s is longer"),
    ("simulate {fmu}/arm.ssp --step 1e-12 --trace {tmp}/t.csv", "not a whole positive number of nanoseconds"),
    ("simulate {fmu}/arm.ssp --set m12.scan_speed=nan --trace {tmp}/t.csv", "m12.scan_speed"),
    ("run --trace-interval 0", "--trace-interval"),
])
def test_nonsense_on_the_command_line_is_refused_naming_the_option(tmp_path, args, named):
    run = lisa_acq(*args.format(fmu=FMU_DIR, tmp=tmp_path).split())
    assert run.returncode in (1, 2), (run.returncode, run.stderr)
    assert named in run.stderr, run.stderr
    assert "panicked" not in run.stderr and "internal error" not in run.stderr


@pytest.mark.parametrize("given", ["copy.ssp", "./copy.ssp", "hard.ssp", "soft.ssp"])
def test_an_output_that_is_an_input_is_refused_by_identity(tmp_path, given):
    copy = tmp_path / "copy.ssp"
    shutil.copy(FMU_DIR / "arm.ssp", copy)
    os.link(copy, tmp_path / "hard.ssp")
    os.symlink(copy, tmp_path / "soft.ssp")
    before = copy.read_bytes()
    run = lisa_acq("simulate", str(copy), "--stop", "0.1", "--trace", str(tmp_path / given))
    assert run.returncode == 1 and "is a file this command reads" in run.stderr, run.stderr
    assert copy.read_bytes() == before


def test_a_trace_onto_an_fmu_the_system_reads_is_refused(tmp_path):
    fmu = tmp_path / "AttitudeControl.fmu"
    shutil.copy(fmu_path("AttitudeControl"), fmu)
    before = fmu.read_bytes()
    (tmp_path / "s.ssd").write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n<ssd:SystemStructureDescription '
        'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" name="s" version="1.0">'
        '<ssd:System name="s"><ssd:Elements><ssd:Component name="a" source="AttitudeControl.fmu"/>'
        '</ssd:Elements></ssd:System></ssd:SystemStructureDescription>')
    run = lisa_acq("simulate", str(tmp_path / "s.ssd"), "--stop", "0.2", "--step", "0.1", "--trace", str(fmu))
    assert run.returncode == 1 and "is a file this command reads" in run.stderr, run.stderr
    assert fmu.read_bytes() == before


def test_two_outputs_on_one_file_are_refused(tmp_path):
    out = tmp_path / "both.out"
    run = lisa_acq("run", "--stop", "1", "--trace", str(out), "--plot", str(out))
    assert run.returncode == 1 and "--trace and --plot name the same file" in run.stderr, run.stderr
    assert "wrote" not in run.stdout and not out.exists()


def test_an_output_directory_that_is_a_file_is_refused_before_any_work(tmp_path):
    taken = tmp_path / "taken"
    taken.write_text("x")
    for args in (["steps", "--out", str(taken)], ["design", "--quick", "--out", str(taken)],
                 ["reproduce", "--quick", "--out", str(taken)]):
        started = time.monotonic()
        run = lisa_acq(*args)
        assert run.returncode == 1 and f"--out {taken}: is a file; give a directory" in run.stderr, run.stderr
        assert time.monotonic() - started < 5, args
    assert taken.read_text() == "x"


def test_an_interrupted_simulate_leaves_the_old_trace_whole(tmp_path):
    trace = tmp_path / "t.csv"
    trace.write_text("the old trace\n")
    p = subprocess.Popen([LISA_ACQ, "simulate", str(FMU_DIR / "constellation.ssp"), "--trace", str(trace)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while not [f for f in tmp_path.iterdir() if f.name.endswith(".partial")] and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 130, err
    assert trace.read_text() == "the old trace\n"
    assert [f.name for f in tmp_path.iterdir()] == ["t.csv"]


# --- Outputs onto special files ----------------------------------------------------------------

@pytest.mark.parametrize("to", ["pipe", "file"])
def test_a_trace_onto_dev_stdout_is_the_standard_output_and_dev_stdout_is_untouched(tmp_path, to):
    """The usual way to pipe a trace; as root, a trace that replaced its target replaced the
    machine's (here the container's) /dev/stdout."""
    before = os.lstat("/dev/stdout"), os.readlink("/dev/stdout")
    out = tmp_path / "out.txt"
    with open(out, "w") as f:  # As `> out.txt` opens it.
        run = subprocess.run([LISA_ACQ, "simulate", str(FMU_DIR / "arm.ssp"), "--stop", "1", "--trace", "/dev/stdout"],
                             stdout=subprocess.PIPE if to == "pipe" else f, stderr=subprocess.PIPE, text=True,
                             timeout=300)
    after = os.lstat("/dev/stdout"), os.readlink("/dev/stdout")
    assert (after[0].st_ino, after[0].st_mode, after[1]) == (before[0].st_ino, before[0].st_mode, before[1])
    assert run.returncode == 0, run.stderr
    text = run.stdout if to == "pipe" else out.read_text()
    # The trace whole, then what simulate prints after it, in that order.
    assert text.startswith("time,"), text[:300]
    rows = text.splitlines()
    assert rows[-1].startswith("simulated '") and rows[-1].endswith("wrote /dev/stdout"), rows[-1]
    assert len(rows) > 10 and all(len(r.split(",")) == len(rows[0].split(",")) for r in rows[1:-1])


def test_a_trace_onto_a_fifo_or_a_link_to_one_streams_to_it_and_keeps_both(tmp_path):
    import threading
    fifo, link = tmp_path / "pipe", tmp_path / "link"
    os.mkfifo(fifo)
    os.symlink(fifo, link)
    for target in (fifo, link):
        got = []
        reader = threading.Thread(target=lambda: got.append(fifo.read_text()), daemon=True)
        reader.start()
        run = subprocess.run([LISA_ACQ, "simulate", str(FMU_DIR / "arm.ssp"), "--stop", "1", "--trace", str(target)],
                             capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr
        # Before waiting on the reader: a FIFO replaced by a file is never written to.
        assert fifo.is_fifo() and link.is_symlink() and os.readlink(link) == str(fifo)
        reader.join(timeout=60)
        assert got and got[0].startswith("time,") and len(got[0].splitlines()) > 10, got
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "pipe"], "no temporary file is left"


def test_a_trace_onto_a_full_device_is_an_error_naming_it_and_the_device_stays(tmp_path):
    # Through a link, so that a regression replaces the link, not the machine's /dev/full.
    full = tmp_path / "full"
    os.symlink("/dev/full", full)
    run = lisa_acq("simulate", str(FMU_DIR / "arm.ssp"), "--stop", "1", "--trace", str(full))
    assert run.returncode == 1, run.stderr
    assert str(full) in run.stderr and "No space left on device" in run.stderr, run.stderr
    assert full.is_symlink() and os.readlink(full) == "/dev/full" and full.is_char_device()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["full"]


def test_a_trace_onto_a_socket_is_refused_by_name_before_any_work(tmp_path):
    import socket
    path = tmp_path / "s.sock"
    with socket.socket(socket.AF_UNIX) as s:
        s.bind(str(path))
        run = lisa_acq("simulate", str(FMU_DIR / "arm.ssp"), "--stop", "1", "--trace", str(path))
    assert run.returncode == 1 and f"--trace {path}: is a socket" in run.stderr, run.stderr
    assert path.is_socket()


def test_outputs_get_the_umasks_mode_and_a_replaced_one_keeps_its_own(tmp_path):
    trace = tmp_path / "t.csv"
    args = [LISA_ACQ, "simulate", str(FMU_DIR / "arm.ssp"), "--stop", "1", "--trace", str(trace)]
    run = subprocess.run(args, capture_output=True, text=True, umask=0o027)
    assert run.returncode == 0, run.stderr
    assert trace.stat().st_mode & 0o7777 == 0o640, oct(trace.stat().st_mode)
    trace.chmod(0o604)
    run = subprocess.run(args, capture_output=True, text=True, umask=0o077)
    assert run.returncode == 0, run.stderr
    assert trace.stat().st_mode & 0o7777 == 0o604, oct(trace.stat().st_mode)
    results = tmp_path / "r.jsonl"
    run = subprocess.run([LISA_ACQ, "mc", "hsm", "--runs", "10", "--results", str(results)], capture_output=True,
                         text=True, umask=0o002, timeout=120)
    assert run.returncode == 0, run.stderr
    assert results.stat().st_mode & 0o7777 == 0o664, oct(results.stat().st_mode)


# --- Every accepted value has a bounded cost ---------------------------------------------------

BOUNDED = """
import math, random, time
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from conftest import Slave, fmu_path

model, seed, version = %r, %r, %r
rng = random.Random(seed)
# The parameters and inputs with their ranges from the FMI 2.0 description: the same variables in
# both standards (fmpy reads no min or max of FMI 3.0's UInt64 structural parameters).
md = read_model_description(str(fmu_path(model)))
limit, worst, accepted = 1.0, 0.0, 0


def draw(v):
    if v.type == "Boolean":
        return rng.random() < 0.5
    lo, hi = float(v.min), float(v.max)
    pick = rng.random()
    if pick < 0.15:
        x = lo
    elif pick < 0.3:
        x = hi
    elif pick < 0.5 and v.start is not None:
        x = float(v.start)
    elif lo > 0:
        x = math.exp(rng.uniform(math.log(lo), math.log(hi)))
    else:
        x = rng.uniform(lo, hi)
    return int(round(x)) if v.type == "Integer" else x


def timed(what, f, *args, **kw):
    global worst
    t = time.perf_counter()
    try:
        return f(*args, **kw)
    finally:
        dt = time.perf_counter() - t
        worst = max(worst, dt)
        assert dt < limit, f"{what} took {dt:.2f} s with {values}"


params = [v for v in md.modelVariables if v.causality == "parameter"]
inputs = [v for v in md.modelVariables if v.causality == "input" and v.type == "Real"]
slave = Slave(model, fmi_version=version)
# Every Real the FMU computes, FMI 3.0's arrays among them.
outputs = [v.name for v in slave.md.modelVariables
           if v.causality in ("output", "calculatedParameter") and v.type in ("Real", "Float64")]
for trial in range(25):
    values = {v.name: draw(v) for v in params}
    if model == "AttitudeControl" and rng.random() < 0.7:
        values["controller"] = rng.choice([0, 1])
        values["internal_rate"] = min(1000.0, values["str_rate"] * rng.randint(1, 10))
    slave.fmu.reset()
    slave.start_time = rng.choice([0.0, rng.uniform(-1e8, 1e8)])
    try:
        timed("initialization", slave.initialize, **values)
    except FMICallException:
        continue
    accepted += 1
    for k in range(15):
        slave.set(**{v.name: rng.uniform(-1e-4, 1e-4) if v.name != "sensor_power" else rng.uniform(0, 1e-9) for v in inputs})
        h = math.exp(rng.uniform(math.log(1e-3), math.log(1.0)))
        timed(f"doStep({h:.4g})", slave.step, h)
        timed("getReal", slave.get_reals, outputs)
print(accepted, worst)
"""


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("model", MODELS)
def test_random_accepted_values_return_within_a_second(model, version):
    run = child(BOUNDED % (model, 20261213, version), timeout=300)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-3000:]
    accepted, worst = run.stdout.split()[-2:]
    assert int(accepted) >= 3, "the draws must reach the stepping, not only be refused"
    print(model, "accepted", accepted, "worst call", worst, "s")


# --- Memory -------------------------------------------------------------------------------------

@pytest.fixture(scope="module", params=[2, 3])
def lifecycle(request, tmp_path_factory):
    """tests/foreign/lifecycle.c: an FMU's whole life through plain C, for valgrind, built for
    FMI 2.0 or (-DFMI3) FMI 3.0; the version and the executable."""
    import fmpy
    version = request.param
    exe = tmp_path_factory.mktemp("lifecycle") / f"lifecycle{version}"
    headers = os.path.join(os.path.dirname(fmpy.__file__), "c-code")
    subprocess.run(["gcc", "-O1", "-g", "-Wall", "-Werror", f"-I{headers}", *(["-DFMI3"] if version == 3 else []),
                    str(FOREIGN / "lifecycle.c"), "-o", str(exe), "-ldl"], check=True)
    return version, exe


@pytest.mark.parametrize("model", MODELS)
def test_an_fmus_whole_life_under_valgrind_has_no_leak_or_invalid_access(model, lifecycle, tmp_path):
    """dlopen, two instances each initialized twice, 200 steps with inputs set and every Real
    (FMI 3.0: every Float64, arrays whole) read, FMU states got, serialized, restored, freed (and
    some left to the freeing of the instance), reset, dlclose."""
    from fmpy import extract, read_model_description
    version, exe = lifecycle
    md = read_model_description(str(fmu_path(model, version)))
    unzipped = extract(str(fmu_path(model, version)), unzipdir=str(tmp_path / "fmu"))
    platform = {2: "linux64", 3: "x86_64-linux"}[version]
    binary = os.path.join(unzipped, "binaries", platform, f"{md.coSimulation.modelIdentifier}.so")
    token = md.guid if version == 2 else md.instantiationToken
    reals = [v for v in md.modelVariables if v.type in ("Real", "Float64") and v.causality != "independent"]
    inputs = [str(v.valueReference) for v in reals if v.causality == "input"]
    outputs = [f"{v.valueReference}*{math.prod(v.shape)}" if v.shape else str(v.valueReference) for v in reals]
    assert version == 2 or model != "AcquisitionCamera" or "34*81" in outputs, "the frame is read whole"
    run = subprocess.run(["valgrind", "--leak-check=full", "--errors-for-leak-kinds=definite", "--error-exitcode=99",
                          str(exe), binary, token, "200", ",".join(inputs) or "-", ",".join(outputs)],
                         capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stderr[-4000:]
    assert "definitely lost: 0 bytes in 0 blocks" in run.stderr, run.stderr[-2000:]
    assert "ERROR SUMMARY: 0 errors" in run.stderr, run.stderr[-2000:]


def test_a_containers_whole_life_under_valgrind_has_no_leak_or_invalid_access(lifecycle, tmp_path):
    """The same life for the arm's container: its system and FMUs loaded from its resources at
    each instantiation, every inner instance and unpacked file released with it."""
    from fmpy import extract, read_model_description
    version, exe = lifecycle
    path = fmu_path("Arm", version)
    md = read_model_description(str(path))
    unzipped = extract(str(path), unzipdir=str(tmp_path / "fmu"))
    platform = {2: "linux64", 3: "x86_64-linux"}[version]
    binary = os.path.join(unzipped, "binaries", platform, f"{md.coSimulation.modelIdentifier}.so")
    token = md.guid if version == 2 else md.instantiationToken
    resources = os.path.join(unzipped, "resources")
    location = f"file://{resources}" if version == 2 else resources + "/"
    reals = [v for v in md.modelVariables if v.type in ("Real", "Float64") and v.causality == "output"]
    outputs = [str(v.valueReference) for v in reals][:60]
    # Its own temporary directory: another test's run beside it unpacks into the shared one.
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    run = subprocess.run(["valgrind", "--leak-check=full", "--errors-for-leak-kinds=definite", "--error-exitcode=99",
                          str(exe), binary, token, "100", "-", ",".join(outputs), location],
                         capture_output=True, text=True, timeout=900, env={**os.environ, "TMPDIR": str(tmp)})
    assert run.returncode == 0, run.stderr[-4000:]
    assert "definitely lost: 0 bytes in 0 blocks" in run.stderr, run.stderr[-2000:]
    assert "ERROR SUMMARY: 0 errors" in run.stderr, run.stderr[-2000:]
    assert list(tmp.iterdir()) == [], "every unpacked file is removed"


def test_a_campaign_resumed_with_another_system_of_the_same_name_is_refused_naming_it(tmp_path):
    first, second = tmp_path / "a", tmp_path / "b"
    first.mkdir(), second.mkdir()
    shutil.copy(FMU_DIR / "single_scan.ssp", first / "single_scan.ssp")
    shutil.copy(FMU_DIR / "single_scan.ssp", second / "single_scan.ssp")
    with zipfile.ZipFile(second / "single_scan.ssp", "a") as z:
        z.writestr("resources/another.txt", "not the same system")
    results = tmp_path / "r.jsonl"
    base = ["mc", "exact", "--speed", "200", "--jitter", "none", "--results", str(results)]
    done = lisa_acq(*base, "--runs", "3", "--system", str(first / "single_scan.ssp"))
    assert done.returncode == 0, done.stderr
    before = results.read_text()
    resumed = lisa_acq(*base, "--runs", "6", "--system", str(second / "single_scan.ssp"))
    assert resumed.returncode == 1, resumed.stderr
    assert "holds the results of another campaign (its system_identity is \"sha256:" in resumed.stderr, resumed.stderr
    assert results.read_text() == before


@pytest.mark.parametrize("name", ["shadow", "shadow.ssd"])
def test_a_file_that_is_not_a_system_is_named_never_echoed(tmp_path, name):
    secret = tmp_path / name
    secret.write_text("root:$6$secrethash:19000:0:99999:7:::\ndaemon:*:19000:0:99999:7:::\n")
    run = lisa_acq("simulate", str(secret), "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1, run.stderr
    assert f"{secret} is not a readable SSP 1.0 file" in run.stderr, run.stderr
    assert "secrethash" not in run.stderr and "daemon" not in run.stderr, run.stderr


def test_an_input_the_physics_cannot_compute_is_an_error_naming_the_variable(tmp_path):
    run = lisa_acq("simulate", str(fmu_path("AcquisitionCamera")), "--set", "AcquisitionCamera.sensor_power=1e300",
                   "--stop", "0.1", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1, run.stderr
    assert "came out NaN for the inputs and parameters given" in run.stderr or "came out inf" in run.stderr, run.stderr
    assert not (tmp_path / "t.csv").exists()


@pytest.mark.parametrize("runs", ["1000000000000", "18446744073709551615", "0"])
def test_a_campaign_count_beyond_the_limit_is_refused_up_front(runs):
    run = lisa_acq("mc", "hsm", "--runs", runs)
    assert run.returncode == 2 and "--runs" in run.stderr and "100000000" in run.stderr, run.stderr


# --- One option table for the command line and Python -----------------------------------------

# What each function of the extension needs besides the keyword tried: paths that do not exist,
# so that a call getting past its option checks fails on the file instead (another class).
NATIVE_CALLS = {
    "simulate": lambda native, kw: native.simulate(path="missing.fmu", **kw),
    "run": lambda native, kw: native.run(system="missing.ssp", **kw),
    "analyse": lambda native, kw: native.analyse(**{"controller": "low", "speed": 6e-6, "attitude_fmu": "missing.fmu", **kw}),
    "radius_of_detection": lambda native, kw: native.radius_of_detection(**{"speed": 6e-6, **kw}),
    "check_campaign": lambda native, kw: native.check_campaign(
        {"model": "hsm", "controller": "low", "speed": 6e-6, "track_width": None, "sigma_uc": native.SIGMA_UC,
         "confidence": native.CONFIDENCE, "jitter": "platform", "system": "missing.ssp", "long_steps": True, **kw},
        10, 1),
}

TRIED = [math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, 1e308, 1e100, 1e-300, 1e-16]


def number_cases():
    from lisa_acq import _native
    return [(name, function) for name, functions in _native.NUMBER_OPTIONS for function in functions]


@pytest.mark.parametrize("name,function", number_cases())
def test_every_number_keyword_is_checked_as_the_command_line_checks_it(name, function):
    """Generated from the shared table: each function refuses a value of each of its number
    keywords exactly when the table does (as `lisa-acq`'s value parsers do), with an OptionError
    naming the keyword, before it reads any file."""
    from lisa_acq import OptionError, _native
    assert function in NATIVE_CALLS, f"the table names {function}, which this test cannot call"
    for x in TRIED:
        try:
            _native.check_number(name, x)
            refused = False
        except OptionError:
            refused = True
        try:
            NATIVE_CALLS[function](_native, {name: x})
            raised = None
        except Exception as e:  # noqa: BLE001 (any class but OptionError is the file's)
            raised = e
        if refused:
            assert isinstance(raised, OptionError) and name in str(raised), (function, name, x, raised)
        else:
            assert not isinstance(raised, OptionError), (function, name, x, raised)


# --- A component that ends the process ---------------------------------------------------------

@pytest.mark.parametrize("code", [0, 3])
def test_an_fmu_calling_exit_in_a_step_fails_the_run_and_leaves_nothing(tmp_path, code):
    """exit(0) inside fmi2DoStep used to end lisa-acq with status 0, no trace and no word, and
    exit(3) left the unpack directory and the trace's temporary file behind."""
    from conftest import foreign_fmu
    fmu = foreign_fmu(tmp_path, "Integrator", "integrator.c", "modelDescription.xml",
                      defines=("EXIT_AT_STEP=3", f"EXIT_CODE={code}"))
    out = tmp_path / "out"
    out.mkdir()
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    run = subprocess.run([LISA_ACQ, "simulate", str(fmu), "--trace", str(out / "t.csv")], capture_output=True,
                         text=True, env={**os.environ, "TMPDIR": str(tmp)}, timeout=60)
    assert run.returncode != 0, run.stderr
    assert "a component ended the process during the run (exit() called from an FMU); the run did not complete" \
        in run.stderr, run.stderr
    assert os.listdir(out) == [] and os.listdir(tmp) == [], (os.listdir(out), os.listdir(tmp))
