"""What Dask costs: the same campaign by ``lisa-acq mc --threads N`` (a whole process), by the
extension in this process (``campaign(threads=N)``) and on a LocalCluster of N worker processes
(``campaign(client=...)``, the client and workers started beforehand, as on a cluster that
serves many campaigns), N = 1 and 2. Every timing computes all runs afresh (a new results file)
with cold workers (no experiment kept from the round before); the fastest of ``rounds`` counts."""

import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from . import URAD, _native
from ._campaign import campaign


def _forget():
    return _native.forget_worker()


def _seconds(work):
    started = time.perf_counter()
    work()
    return time.perf_counter() - started


def bench(exe, model, speed, runs, rounds):
    from distributed import Client, LocalCluster

    exe = shutil.which(exe) or exe
    print(f"{runs} runs of the {model} model at {speed:g} urad/s, 50 mHz controller; seconds, the fastest of {rounds}")
    print(f"{'threads':>8} {'lisa-acq mc':>12} {'in-process':>11} {'Dask':>8} {'Dask/mc':>8} {'Dask/in-process':>16}")
    with tempfile.TemporaryDirectory(prefix="lisa-acq-bench-") as scratch:
        fresh = iter(Path(scratch) / f"r{k}.jsonl" for k in range(10**9))
        for n in (1, 2):
            command = [exe, "mc", model, "--speed", str(speed), "--runs", str(runs), "--threads", str(n)]
            options = dict(model=model, speed=speed * URAD, runs=runs)
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0")
            with cluster, Client(cluster) as client:
                client.run(lambda: __import__("lisa_acq._native"))
                workers = list(client.scheduler_info()["workers"])
                times = {"cli": [], "local": [], "dask": []}
                # The three ways in turn, round after round, so that the machine's drift hits all.
                for _ in range(rounds):
                    times["cli"].append(_seconds(lambda: subprocess.run(
                        command + ["--results", str(next(fresh))], check=True, capture_output=True)))
                    times["local"].append(_seconds(lambda: campaign(**options, threads=n, results=next(fresh))))
                    client.gather([client.submit(_forget, pure=False, workers=[w]) for w in workers])
                    times["dask"].append(_seconds(lambda: campaign(**options, client=client, results=next(fresh))))
            cli, local, dask = (min(times[k]) for k in ("cli", "local", "dask"))
            print(f"{n:>8} {cli:>12.3f} {local:>11.3f} {dask:>8.3f} {dask / cli:>8.3f} {dask / local:>16.3f}")
