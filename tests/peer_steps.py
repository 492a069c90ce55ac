"""The containers at a system simulator's step in two other masters, fmpy and libcosim: the
columns of docs/step-size.md's container table that our master cannot compute itself.

For each run (seed 1 to N), `lisa_acq.run(system, seed)` gives the acquisition at the system's
own 2.5 ms and the parameters it configured (drawn directions and seeds, designed track widths).
The system's container (Arm.fmu, Constellation.fmu), given those parameters as start values, is
then stepped by fmpy and by libcosim at each host step until every arm's `link_state` is 5
(established) or the stop time. Per system, master and host step: runs established / runs, the
mean time at which the host sees the last arm established (its first communication point after
it), and whether every arm's phases (`arm<i><j>.receiver_hit` to `.established`) equal the
run's at 2.5 ms to the last bit, run by run.

    target/test-venv/bin/python tests/peer_steps.py [--runs-arm 20] [--runs-constellation 8]
        [--host-steps 0.01,0.05,0.1,0.2,1,10] [--out docs] [--jobs 2]

writes docs/step-size-peers.json and docs/step-size-peers.md. tests/test_step_size.py runs it
small."""

import argparse
import concurrent.futures
import json
import os
import pathlib
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
HOST_STEPS = [0.01, 0.05, 0.1, 0.2, 1.0, 10.0]
SYSTEMS = {"arm": "Arm", "constellation": "Constellation"}
PHASES = ["receiver_hit", "receiver_pointed", "scanner_detects", "scanner_pointed", "established"]
ESTABLISHED = 5


def reference(system, seed):
    """The run at the system's own step: each arm's phases and the configured parameters."""
    import lisa_acq

    run = lisa_acq.run(system, seed=seed)
    arms = {f"arm{a.scanner}{a.waiter}": a.timeline for a in run.arms}
    return {"arms": arms, "parameters": run.parameters, "stop": run.stop}


def in_fmpy(fmu, host_step, ref):
    import fmpy

    md = fmpy.read_model_description(fmu)
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    states = [vrs[f"{arm}.link_state"] for arm in ref["arms"]]
    parameters = {v.name for v in md.modelVariables if v.causality == "parameter"}
    seen = {}

    def step_finished(t, recorder):
        if all(s == ESTABLISHED for s in recorder.fmu.getInteger(states)):
            seen["established"] = t
            return False
        return True

    outputs = [f"{arm}.{p}" for arm in ref["arms"] for p in PHASES]
    result = fmpy.simulate_fmu(fmu, stop_time=ref["stop"], output_interval=host_step, output=outputs,
                               start_values={k: v for k, v in ref["parameters"].items() if k in parameters},
                               step_finished=step_finished)
    return seen.get("established"), {name: float(result[name][-1]) for name in outputs}


def in_libcosim(fmu, host_step, ref):
    from libcosimpy.CosimEnums import CosimVariableCausality, CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    step_ns = int(round(host_step * 1e9))
    execution = CosimExecution.from_step_size(step_size=step_ns)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    slave = execution.add_local_slave(CosimLocalSlave(fmu_path=fmu, instance_name="container"))
    variables = {v.name.decode(): v for v in execution.slave_variables(slave)}
    for name, value in ref["parameters"].items():
        v = variables.get(name)
        if v is None or v.causality != CosimVariableCausality.PARAMETER.value:
            continue
        if v.type == CosimVariableType.REAL.value:
            execution.real_initial_value(slave, v.reference, float(value))
        elif v.type == CosimVariableType.INTEGER.value:
            execution.integer_initial_value(slave, v.reference, int(value))
        elif v.type == CosimVariableType.BOOLEAN.value:
            execution.boolean_initial_value(slave, v.reference, bool(value))
    states = [variables[f"{arm}.link_state"].reference for arm in ref["arms"]]
    outputs = [f"{arm}.{p}" for arm in ref["arms"] for p in PHASES]
    established, steps = None, int(round(ref["stop"] / host_step))
    for _ in range(steps):
        if not execution.step(step_count=1):
            sys.exit("libcosim could not step the container")
        if all(s == ESTABLISHED for s in observer.last_integer_values(slave, states)):
            established = execution.status().current_time / 1e9
            break
    values = observer.last_real_values(slave, [variables[n].reference for n in outputs])
    return established, dict(zip(outputs, map(float, values)))


MASTERS = {"fmpy": in_fmpy, "libcosim": in_libcosim}


def one(task):
    system, master, host_step, seed, ref = task
    fmu = str(ROOT / "target" / "fmu" / f"{SYSTEMS[system]}.fmu")
    established, phases = MASTERS[master](fmu, host_step, ref)
    expected = {f"{arm}.{p}": t for arm, timeline in ref["arms"].items() for p, t in timeline.items()}
    identical = all(phases[name] == (-1.0 if t is None else t) for name, t in expected.items())
    return system, master, host_step, seed, established, identical


def compute(runs, host_steps, jobs):
    refs = {(system, seed): reference(system, seed) for system, n in runs.items() for seed in range(1, n + 1)}
    tasks = [(system, master, h, seed, refs[(system, seed)])
             for system, n in runs.items() for master in MASTERS for h in host_steps for seed in range(1, n + 1)]
    points = {}
    with concurrent.futures.ProcessPoolExecutor(max_workers=jobs) as pool:
        for system, master, h, seed, established, identical in pool.map(one, tasks):
            p = points.setdefault((system, master, h), {"system": system, "master": master, "host_step": h,
                                                        "runs": 0, "established": 0, "times": [], "identical": True})
            p["runs"] += 1
            if established is not None:
                p["established"] += 1
                p["times"].append(established)
            p["identical"] &= identical
    own = []
    for system, n in runs.items():
        # A run counts once every arm is established, at the last one's time.
        arms = [[t["established"] for t in refs[(system, s)]["arms"].values()] for s in range(1, n + 1)]
        done = [max(times) for times in arms if None not in times]
        own.append({"system": system, "runs": n, "established": len(done),
                    "mean_time": sum(done) / len(done) if done else None})
    for p in points.values():
        p["mean_time"] = sum(p["times"]) / len(p["times"]) if p["times"] else None
        del p["times"]
    return {"own": own, "points": list(points.values()), "host_steps": host_steps}


def markdown(study, command):
    steps = study["host_steps"]
    lines = [
        "# The containers in fmpy and libcosim at a system simulator's step",
        "",
        f"Made by `{command}`. For seeds 1 to N, `lisa_acq.run(system, seed)` runs the acquisition at the "
        "system's own 2.5 ms and gives the parameters it configured; the system's container "
        "(`target/fmu/Arm.fmu`, `Constellation.fmu`), given them as start values, is stepped by fmpy "
        "(`simulate_fmu`) and by libcosim at each host step until every arm's `link_state` is 5. Each cell: "
        "runs established / runs, the mean time at which the host sees the last arm established (its first "
        "communication point after the link closed inside) [s], and whether every phase of every arm "
        "(`arm<i><j>.receiver_hit` to `.established`, the container's outputs) equals the run's at 2.5 ms, "
        "to the bit, run by run. The seeds are `lisa-acq run`'s, not the step study's campaign's, so "
        "the runs are not those of [step-size.md](step-size.md)'s container table.",
        "",
        "| system | master | " + " | ".join(f"{h * 1e3:g} ms" for h in steps) + " |",
        "|---|---|" + "---|" * len(steps),
    ]
    for own in study["own"]:
        system = own["system"]
        mean = "-" if own["mean_time"] is None else f"{own['mean_time']:.3f}"
        lines.append(f"| {system} | lisa-acq run, 2.5 ms | {own['established']}/{own['runs']}, {mean} (inside) |"
                     + " |" * (len(steps) - 1))
        for master in MASTERS:
            cells = []
            for h in steps:
                p = next(p for p in study["points"] if (p["system"], p["master"], p["host_step"]) == (system, master, h))
                mean = "-" if p["mean_time"] is None else f"{p['mean_time']:.3f}"
                cells.append(f"{p['established']}/{p['runs']}, {mean}, {'identical' if p['identical'] else 'differs'}")
            lines.append(f"| {system} | {master} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write(path, text):
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs-arm", type=int, default=20)
    p.add_argument("--runs-constellation", type=int, default=8)
    p.add_argument("--host-steps", default=",".join(f"{h:g}" for h in HOST_STEPS),
                   help="host steps [s], comma-separated")
    p.add_argument("--out", type=pathlib.Path, default=ROOT / "docs")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = p.parse_args(argv)
    host_steps = [float(h) for h in a.host_steps.split(",")]
    if any(not (h > 0) for h in host_steps) or a.runs_arm < 0 or a.runs_constellation < 0 or a.jobs < 1:
        p.error("host steps must be positive, runs not negative, jobs at least 1")
    runs = {k: n for k, n in [("arm", a.runs_arm), ("constellation", a.runs_constellation)] if n > 0}
    started = time.monotonic()
    study = compute(runs, host_steps, a.jobs)
    command = "target/test-venv/bin/python tests/peer_steps.py " + " ".join(argv if argv is not None else sys.argv[1:])
    a.out.mkdir(parents=True, exist_ok=True)
    write(a.out / "step-size-peers.json", json.dumps(study, indent=1) + "\n")
    write(a.out / "step-size-peers.md", markdown(study, command.strip()))
    print(f"wrote {a.out / 'step-size-peers.md'} in {time.monotonic() - started:.0f} s")


if __name__ == "__main__":
    main()
