"""``python -m lisa_acq mc``: a single-scan campaign on a Dask cluster (``--scheduler``) or on a
LocalCluster of this machine's cores, with the options of ``lisa-acq mc`` (angles in urad,
speeds in urad/s, as the CLI takes them). ``python -m lisa_acq bench``: what Dask costs
against ``lisa-acq mc`` on the same runs."""

import argparse
import os
import sys
from pathlib import Path

from . import URAD, _native, analytic
from ._campaign import MODELS, campaign, checked


def _positive(text):
    x = float(text)
    if not x > 0 or x != x or x == float("inf"):
        raise argparse.ArgumentTypeError(f"{text} is not a positive finite number")
    return x


def _campaign_options(p):
    p.add_argument("model", choices=MODELS, help="the model of the scan")
    p.add_argument("--controller", choices=("low", "mid"), default="low")
    p.add_argument("--speed", type=_positive, default=6.0, help="scan speed gamma [urad/s] (default 6)")
    p.add_argument(
        "--track-width", type=_positive, help="track width D_t [urad] (default: the width for an analytical 4.55 %%)"
    )
    p.add_argument("--sigma-uc", type=_positive, default=analytic.SIGMA_UC / URAD, help="sigma_uc [urad]")
    p.add_argument("--confidence", type=_positive, default=analytic.CONFIDENCE, help="R_uc = F sigma_uc")
    p.add_argument("--jitter", choices=("platform", "frozen", "none"), default="platform")
    p.add_argument("--runs", type=int, default=1000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--system", type=Path, help="system of the exact model (default: the bundled single_scan.ssp)")
    p.add_argument("--base-steps", action="store_true", help="exact model: the base step throughout")


def _arguments(a):
    return dict(
        model=a.model,
        controller=a.controller,
        speed=a.speed * URAD,
        track_width=None if a.track_width is None else a.track_width * URAD,
        runs=a.runs,
        seed=a.seed,
        sigma_uc=a.sigma_uc * URAD,
        confidence=a.confidence,
        jitter=a.jitter,
        long_steps=not a.base_steps,
        system=a.system,
    )


def _mc(a, parser):
    from distributed import Client, LocalCluster

    # Every option checked before a cluster starts, as lisa-acq mc checks them.
    options = _arguments(a)
    try:
        checked(**{k: options.pop(k) for k in ("model", "controller", "speed", "track_width", "runs", "seed")},
                shard_size=a.shard_size, threads=None, **options)
    except ValueError as e:
        parser.error(str(e))

    # The CLI's default, target/mc/ of this directory (a clone's root: where lisa-acq mc puts it).
    results = a.results or Path("target/mc") / _native.results_name(
        a.model, a.controller, a.speed, a.track_width, a.jitter, a.runs, a.seed, a.base_steps
    )
    if a.scheduler:
        client = Client(a.scheduler)
    else:
        workers = a.workers or os.cpu_count() or 1
        client = Client(LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0"))
    with client:
        c = campaign(**_arguments(a), results=results, client=client, shard_size=a.shard_size)
    workers = a.scheduler or f"a LocalCluster of {a.workers or os.cpu_count()} workers"
    print(f"{a.model} model, controller {a.controller}, jitter {a.jitter}: gamma {a.speed:g} urad/s, on {workers}")
    print(
        f"  P_fail {100 * c.p_fail:.4f} % [{100 * c.interval[0]:.4f}, {100 * c.interval[1]:.4f}] "
        f"(95 % Clopper-Pearson), {c.misses} misses of {c.inside} receivers inside R_uc"
    )
    print(f"  receivers outside R_uc: {100 * c.outside / c.runs:.3f} % ({c.outside} of {c.runs})")
    print(f"  mean time to find the receiver: {c.mean_time:.3f} s; {c.computed} runs computed; results in {results}")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m lisa_acq", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    mc = commands.add_parser("mc", help="a single-scan campaign on a Dask cluster")
    _campaign_options(mc)
    mc.add_argument("--scheduler", help="the Dask scheduler, tcp://HOST:8786 (default: a LocalCluster)")
    mc.add_argument("--workers", type=int, help="LocalCluster workers (default: all cores)")
    mc.add_argument("--shard-size", type=int, help="runs per shard (default: about four shards per worker)")
    mc.add_argument("--results", type=Path, help="results file (JSON lines; resumable, shared with lisa-acq mc)")
    bench = commands.add_parser("bench", help="Dask's overhead: 1 and 2 local workers against lisa-acq mc")
    bench.add_argument("--exe", default="lisa-acq", help="the lisa-acq executable (default: on PATH)")
    bench.add_argument("--model", choices=MODELS, default="hsm")
    bench.add_argument("--speed", type=_positive, default=6.0, help="[urad/s]")
    bench.add_argument("--runs", type=int, default=10_000)
    bench.add_argument("--rounds", type=int, default=7, help="timings per way; the fastest counts")
    a = parser.parse_args(argv)
    if a.command == "mc":
        _mc(a, parser)
    else:
        from ._bench import bench

        bench(a.exe, a.model, a.speed, a.runs, a.rounds)


if __name__ == "__main__":
    sys.exit(main())
