"""The containers: a system packed as one FMU that runs its components at their own step inside
each step of its host. Imported as a system simulator would (fmpy, libcosim), at host steps far
longer than the camera's 2.5 ms, they must give the answer of the system run at its own step by
lisa-acq: the very same numbers where the host step is a multiple of the inner one."""

import json
import shutil
import subprocess
import sys

import fmpy
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import FMU3_DIR, FMU_DIR, ROOT, SystemFile, fmu_path
from test_import import integrator, last_row, lisa_acq, system  # noqa: F401 (fixture)

CONTAINERS = ["Arm", "Constellation", "SingleScan"]
SYSTEM_OF = {"Arm": "arm", "Constellation": "constellation", "SingleScan": "single_scan"}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The final outputs of `lisa-acq simulate` of each standard's arm system at its own step."""
    rows = {}
    for version, directory in [(2, FMU_DIR), (3, FMU3_DIR)]:
        trace = tmp_path_factory.mktemp("reference") / "arm.csv"
        run = lisa_acq("simulate", str(directory / "arm.ssp"), "--trace", str(trace), "--trace-interval", "300")
        assert run.returncode == 0, run.stderr
        rows[version] = {k: float(v) for k, v in last_row(trace).items()}
    return rows


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("name", CONTAINERS)
def test_every_packaged_container_is_valid_for_fmpy(name, version):
    path = fmu_path(name, version)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    assert float(md.defaultExperiment.stepSize) == SystemFile(SYSTEM_OF[name]).step, "the system's step is the container's"
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert len(outputs) > 10 and all("." in n for n in outputs), "every output is <component>.<variable>"
    units = {v.name: v.unit for v in md.modelVariables}
    assert "rad" in units.values() and "rad" in {u.name for u in md.unitDefinitions}, "units are carried over"


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("host_step", [0.1, 1.0])
def test_the_arm_container_at_a_hosts_step_gives_the_systems_answer_exactly(host_step, version, reference):
    result = fmpy.simulate_fmu(str(fmu_path("Arm", version)), output_interval=host_step)
    assert result["time"][-1] == pytest.approx(300.0)
    ours = reference[version]
    assert ours["m12.pointed_time"] > 0 and ours["m21.pointed_time"] > 0, "the arm establishes its link"
    for name in ("m12.pointed_time", "m21.pointed_time"):
        assert float(result[name][-1]) == ours[name]
    outputs = [n for n in result.dtype.names if n != "time" and n in ours]
    assert len(outputs) > 20
    differing = {n: (float(result[n][-1]), ours[n]) for n in outputs if float(result[n][-1]) != ours[n]}
    assert not differing


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("name", ["Arm", "Constellation"])
def test_a_container_shows_each_arms_timeline_as_lisa_acq_run_times_it(name, version, tmp_path):
    """At a host step of 1 s the host reads each phase at the time it happened inside, to the
    bit, and the link state of every arm is established."""
    summary = tmp_path / "summary.json"
    directory = {2: FMU_DIR, 3: FMU3_DIR}[version]
    run = lisa_acq("run", "--as-written", str(directory / f"{SYSTEM_OF[name]}.ssp"), "--summary", str(summary))
    assert run.returncode == 0, run.stderr
    arms = json.loads(summary.read_text())["arms"]
    assert len(arms) == {"Arm": 1, "Constellation": 3}[name]
    result = fmpy.simulate_fmu(str(fmu_path(name, version)), output_interval=1.0)
    for arm in arms:
        prefix = f"arm{arm['scanner']}{arm['waiter']}"
        for phase, time in arm["timeline"].items():
            assert time is not None and time > 0, (prefix, phase)
            assert float(result[f"{prefix}.{phase}"][-1]) == time, (prefix, phase)
        assert int(result[f"{prefix}.link_state"][-1]) == 5
        first = result[f"{prefix}.receiver_hit"]
        assert float(first[0]) == -1.0, "no phase before it happens"


def test_libcosim_runs_two_containers_side_by_side_with_the_systems_answer(reference):
    arm = str(fmu_path("Arm"))
    for step_ns in (100_000_000, 1_000_000_000):
        run = subprocess.run([sys.executable, str(ROOT / "tests" / "cosim_container.py"), str(step_ns), "300", arm, arm],
                             capture_output=True, text=True, timeout=600)
        assert run.returncode == 0, run.stderr[-3000:]
        out = json.loads(run.stdout.strip().splitlines()[-1])
        assert out["time"] == pytest.approx(300.0)
        for instance in ("container0", "container1"):
            for name in ("m12.pointed_time", "m21.pointed_time"):
                assert out["final"][instance][name] == reference[2][name], (step_ns, instance, name)


def test_two_instances_and_two_containers_in_one_fmpy_process_keep_apart(reference, tmp_path):
    """Two instances of one container share its loaded binary; each runs its own system. A
    second container beside them runs its own."""
    arm, scan = fmu_path("Arm"), fmu_path("SingleScan")
    unzipped = {p: extract(str(p), unzipdir=str(tmp_path / p.stem)) for p in (arm, scan)}
    slaves = []
    for i, path in enumerate([arm, arm, scan]):
        md = read_model_description(str(path))
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped[path], modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName=f"i{i}")
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        slaves.append((s, md))
    vrs = {v.name: v.valueReference for v in slaves[0][1].modelVariables}
    t = 0.0
    for _ in range(60):
        for s, _ in slaves:
            s.doStep(currentCommunicationPoint=t, communicationStepSize=5.0)
        t += 5.0
    for s, _ in slaves[:2]:
        got = s.getReal([vrs["m12.pointed_time"], vrs["m21.pointed_time"]])
        assert got == [reference[2]["m12.pointed_time"], reference[2]["m21.pointed_time"]]
    for s, _ in slaves:
        s.terminate()
        s.freeInstance()


def test_the_fmu_state_of_a_container_is_the_whole_systems(tmp_path):
    path = fmu_path("Arm")
    md = read_model_description(str(path))
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    vrs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=str(tmp_path / "u")),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="state")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    t = 0.0
    while t < 20.0:
        s.doStep(currentCommunicationPoint=t, communicationStepSize=1.0)
        t += 1.0
    state = s.getFMUstate()
    serialized = s.serializeFMUstate(state)
    s.freeFMUstate(state)

    def run_on(t):
        while t < 60.0:
            s.doStep(currentCommunicationPoint=t, communicationStepSize=1.0)
            t += 1.0
        return s.getReal(vrs)

    first = run_on(20.0)
    restored = s.deSerializeFMUstate(serialized)
    s.setFMUstate(restored)
    s.freeFMUstate(restored)
    assert run_on(20.0) == first, "the system goes on from the restored state as it did the first time"
    s.terminate()
    s.freeInstance()


def test_a_container_of_foreign_fmus_takes_a_shorter_last_step_where_the_hosts_is_no_multiple(
        integrator, tmp_path):  # noqa: F811 (fixture)
    """Two of tests/foreign's integrators in a chain, inside steps of 0.1 s, stepped by a host at
    0.25 s: each host step is 0.1, 0.1 and 0.05 s inside, never longer than 0.1 s."""
    ssd = system(tmp_path, integrator)
    container = tmp_path / "Two.fmu"
    run = lisa_acq("container", str(ssd), "--step", "0.1", "--out", str(container), "--model-identifier", "Two")
    assert run.returncode == 0, run.stderr
    assert validate_fmu(str(container)) == []
    result = fmpy.simulate_fmu(str(container), output_interval=0.25, stop_time=1.0)
    assert result["a.steps"][-1] == 12, "three inner steps per host step"
    inner = [0.1, 0.1, 0.05] * 4
    a = b = 0.0
    for h in inner:  # Jacobi: b takes a's output from the start of each step
        a, b = a + 2.0 * 1.0 * h, b + 2.0 * a * h
    assert result["a.x"][-1] == pytest.approx(a, rel=1e-12)
    assert result["b.x"][-1] == pytest.approx(b, rel=1e-12)
    assert "b.u" not in result.dtype.names, "a connected input is the system's own"
    md = read_model_description(str(container))
    assert {v.name for v in md.modelVariables if v.causality == "input"} == {"a.u"}
    assert {v.name for v in md.modelVariables if v.causality == "parameter"} == {"a.k", "b.k"}


def test_the_container_command_refuses_what_it_cannot_make_naming_it(integrator, tmp_path):  # noqa: F811
    ssd = system(tmp_path, integrator)
    run = lisa_acq("container", str(ssd), "--out", str(tmp_path / "x.fmu"))
    assert run.returncode != 0 and "--step" in run.stderr, run.stderr
    run = lisa_acq("container", str(ssd), "--step", "0.1", "--model-identifier", "1x", "--out", str(tmp_path / "x.fmu"))
    assert run.returncode != 0 and "C identifier" in run.stderr, run.stderr
    run = lisa_acq("container", str(ssd), "--step", "1e-12", "--out", str(tmp_path / "x.fmu"))
    assert run.returncode != 0 and "--step" in run.stderr and "nanoseconds" in run.stderr, run.stderr
    run = lisa_acq("container", str(ssd), "--step", "0.1", "--out", str(ssd))
    assert run.returncode != 0 and "reads" in run.stderr, run.stderr
    assert not (tmp_path / "x.fmu").exists()


def test_a_container_whose_description_was_edited_is_refused_at_instantiation(tmp_path):
    import zipfile
    edited = tmp_path / "Arm.fmu"
    with zipfile.ZipFile(fmu_path("Arm")) as src, zipfile.ZipFile(edited, "w") as dst:
        for item in src.infolist():
            data = src.read(item.filename)
            if item.filename == "resources/container.json":
                data = data.replace(b'"step": 0.0025', b'"step": 0.25')
            dst.writestr(item, data)
    run = lisa_acq("simulate", str(edited), "--trace", str(tmp_path / "t.csv"), "--step", "1")
    assert run.returncode != 0
    assert "not the digest of its contents" in run.stderr, run.stderr


def test_the_open_arm_takes_its_attitudes_from_the_host_and_establishes_its_link(tmp_path):
    """ArmOpen leaves the platform to the host: here two AttitudeControl FMUs, stepped by fmpy
    beside the container at 100 ms, whose attitudes are set on its inputs a1.att_x ... a2.att_y
    before each step (held over the step, as a host does)."""
    def slave(path, name):
        md = read_model_description(str(path))
        s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=str(tmp_path / name)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        return s, {v.name: v.valueReference for v in md.modelVariables}

    arm, avr = slave(fmu_path("ArmOpen"), "arm")
    assert {n for n in avr if n.endswith((".att_x", ".att_y")) and n.startswith("a")} == {
        "a1.att_x", "a1.att_y", "a2.att_x", "a2.att_y"}
    attitudes = [slave(fmu_path("AttitudeControl"), f"a{i}") for i in (1, 2)]
    t, h = 0.0, 0.1
    while t < 120.0:
        for i, (a, vr) in enumerate(attitudes, start=1):
            x, y = a.getReal([vr["att_x"], vr["att_y"]])
            arm.setReal([avr[f"a{i}.att_x"], avr[f"a{i}.att_y"]], [x, y])
        for s, _ in [(arm, None), *attitudes]:
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
    pointed = arm.getReal([avr["m12.pointed_time"], avr["m21.pointed_time"]])
    assert all(p > 0 for p in pointed), pointed
    for s, _ in [(arm, None), *attitudes]:
        s.terminate()
        s.freeInstance()


BOUNDED = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" name="fed" version="1.0">
  <ssd:System name="fed">
    <ssd:Connectors>
      <ssd:Connector name="u_both" kind="input"><ssc:Real/></ssd:Connector>
      <ssd:Connector name="x_of_a" kind="output"><ssc:Real/></ssd:Connector>
    </ssd:Connectors>
    <ssd:Elements>
      <ssd:Component name="a" source="resources/Integrator.fmu">
        <ssd:Connectors><ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="x" kind="output"><ssc:Real/></ssd:Connector></ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="b" source="resources/Integrator.fmu">
        <ssd:Connectors><ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector></ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startConnector="u_both" endElement="a" endConnector="u"/>
      <ssd:Connection startConnector="u_both" endElement="b" endConnector="u"/>
      <ssd:Connection startElement="a" startConnector="x" endConnector="x_of_a"/>{extra}
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"""


def test_the_systems_own_connectors_are_the_containers_variables_of_their_kind(integrator, tmp_path):  # noqa: F811
    (tmp_path / "resources").mkdir()
    shutil.copy(integrator, tmp_path / "resources" / "Integrator.fmu")
    ssd = tmp_path / "fed.ssd"
    ssd.write_text(BOUNDED.format(extra=""))
    out = tmp_path / "Fed.fmu"
    run = lisa_acq("container", str(ssd), "--step", "0.1", "--out", str(out))
    assert run.returncode == 0, run.stderr
    assert validate_fmu(str(out)) == []
    md = read_model_description(str(out))
    by_causality = {c: {v.name for v in md.modelVariables if v.causality == c} for c in ("input", "output")}
    assert by_causality == {"input": {"u_both"}, "output": {"x_of_a"}}, by_causality
    result = fmpy.simulate_fmu(str(out), output_interval=0.25, stop_time=1.0, start_values={"u_both": 3.0})
    assert result["x_of_a"][-1] == pytest.approx(2.0 * 3.0 * 1.0, rel=1e-12), "u_both sets a.u (and b.u)"
    # The system the container carries keeps its own connectors: packed again, it is the same.
    import zipfile
    with zipfile.ZipFile(out) as z:
        (tmp_path / "inner.ssp").write_bytes(z.read("resources/system.ssp"))
    again = tmp_path / "Again.fmu"
    run = lisa_acq("container", str(tmp_path / "inner.ssp"), "--out", str(again))
    assert run.returncode == 0, run.stderr
    md_again = read_model_description(str(again))
    assert {c: {v.name for v in md_again.modelVariables if v.causality == c} for c in ("input", "output")} == by_causality
    ssd.write_text(BOUNDED.format(extra='\n      <ssd:Connection startElement="a" startConnector="x" endConnector="x_of_a"/>'))
    run = lisa_acq("container", str(ssd), "--step", "0.1", "--out", str(tmp_path / "Twice.fmu"))
    assert run.returncode != 0 and "already fed" in run.stderr, run.stderr


def test_fmpy_and_libcosim_step_the_containers_to_the_runs_phases_exactly(tmp_path):
    """tests/peer_steps.py, small: the columns of docs/step-size-peers.md, every phase of every
    arm at 0.1 s and 10 s host steps equal to lisa_acq.run's at 2.5 ms."""
    sys.path.insert(0, str(ROOT / "tests"))
    import peer_steps

    peer_steps.main(["--runs-arm", "2", "--runs-constellation", "1", "--host-steps", "0.1,10", "--out", str(tmp_path),
                     "--jobs", "2"])
    study = json.loads((tmp_path / "step-size-peers.json").read_text())
    assert len(study["points"]) == 2 * 2 * 2
    for p in study["points"]:
        assert p["identical"] and p["established"] == p["runs"] > 0, p
        assert p["mean_time"] >= next(o["mean_time"] for o in study["own"] if o["system"] == p["system"])
    assert "| arm | libcosim | 2/2, " in (tmp_path / "step-size-peers.md").read_text()
