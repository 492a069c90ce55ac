"""Single-scan Monte Carlo campaigns of P_fail, on the local cores or on a Dask cluster.

Run i's seed is SplitMix64 of the campaign's seed and i (``campaign::run_seed``), whoever
computes it: a shard is only a list of run indices and has no seed of its own, so any number of
workers and shards gives the same records, bit for bit. The process that calls ``campaign``
holds the results file (locked) and appends each shard's runs as they arrive, each checked
(its seed, its record against the receiver that seed draws) before it counts; a campaign whose
client or workers die resumes from the file without recomputing what it holds, and
``lisa-acq mc`` resumes it as well (the file is the CLI's).
"""

import math
import numbers
import os
import tempfile
import uuid
from dataclasses import dataclass
from pathlib import Path

from . import _native
from ._errors import OptionError
from ._files import resolve_system
from ._tables import table

#: The models of a scan, as the library spells them.
MODELS = _native.SCAN_MODELS

#: The most runs in one shard: what a lost worker can take with it.
MAX_SHARD = 4096


@dataclass(frozen=True)
class Campaign:
    """A finished campaign.

    - ``p_fail``: the misses among the receivers inside R_uc, ``interval``: its 95 %
      Clopper-Pearson interval, ``misses`` of ``inside``;
    - ``outside``: the receivers drawn outside R_uc (not counted in P_fail), of ``runs``;
    - ``mean_time`` [s]: the mean time into the scan at which receivers were found;
    - ``records``: every run in run order: "run", "receiver_x", "receiver_y" [rad], "inside",
      "detected", "time" [s] (NaN where not found), NumPy arrays or a DataFrame;
    - ``computed``: the runs this call computed (the others were in the results file);
    - ``results``: the results file, None if it was temporary.
    """

    p_fail: float
    interval: tuple
    misses: int
    inside: int
    outside: int
    runs: int
    mean_time: float
    records: object
    computed: int
    results: object


def _spec(model, controller, speed, track_width, sigma_uc, confidence, jitter, long_steps, system):
    return {
        "model": model,
        "controller": controller,
        "speed": float(speed),
        "track_width": None if track_width is None else float(track_width),
        "sigma_uc": float(_native.SIGMA_UC if sigma_uc is None else sigma_uc),
        "confidence": float(_native.CONFIDENCE if confidence is None else confidence),
        "jitter": jitter,
        "system": None if system is None else str(resolve_system(system)),
        "long_steps": bool(long_steps),
    }


def _count(name, value, least):
    """An integer argument as the Rust side takes it (u64), or an OptionError naming it: the ranges
    themselves are checked once, by the campaign's own check, for Python and the CLI alike."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise OptionError(f"{name}: {value!r} is not an integer")
    if not least <= value < 2**64:
        raise OptionError(f"{name}: {value} is not an integer from {least} to 2**64 - 1")
    return int(value)


def checked(model, controller, speed, track_width, runs, seed, shard_size, *, sigma_uc, confidence, jitter,
            long_steps, system, threads):
    """The arguments of :func:`campaign`, checked before anything runs (the ranges by the same
    check as ``lisa-acq mc``'s), as (spec, runs, seed, threads); an OptionError names the first
    argument out of its range."""
    runs, seed = _count("runs", runs, 1), _count("seed", seed, 0)
    threads = (os.cpu_count() or 1) if threads is None else _count("threads", threads, 1)
    if shard_size is not None and not 1 <= _count("shard_size", shard_size, 1) <= MAX_SHARD:
        raise OptionError(f"shard_size: {shard_size} is not between 1 and {MAX_SHARD}")
    spec = _spec(model, controller, speed, track_width, sigma_uc, confidence, jitter, long_steps, system)
    _native.check_campaign(_on_this_machine(spec), runs, threads)
    return spec, runs, seed, threads


def _on_this_machine(spec):
    """The spec with the bundled single-scan system of this machine's package where none is given."""
    if spec["system"] is not None:
        return spec
    return dict(spec, system=str(resolve_system("single_scan")))


def compute_shard(spec, seed, runs):
    """Runs ``runs`` (a NumPy array of indices) of the campaign ``spec`` seeded ``seed``, in this process (a Dask
    worker's); returns them as the results file's lines."""
    return _native.compute_shard(_on_this_machine(spec), seed, runs.tolist())


def _shards(missing, size):
    return [missing[k : k + size] for k in range(0, len(missing), size)]


def _distributed(spec, runs, seed, results, client, shard_size):
    from distributed import as_completed

    ledger = _native.Ledger(_on_this_machine(spec), runs, seed, results)
    try:
        missing = ledger.missing()
        if len(missing):
            threads = sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values()) or 1
            # A shard costs the scheduler and the client a few milliseconds: about four per worker
            # thread balance the load without costing a campaign of 1e4 runs a tenth of its time.
            size = shard_size or max(1, min(MAX_SHARD, math.ceil(len(missing) / (4 * threads))))
            tag = uuid.uuid4().hex[:12]
            # Only the iterator holds the futures, and each is released once its lines are in the
            # file: a worker lost later costs nothing, one lost before is recomputed by Dask.
            pending = as_completed(
                [
                    # The indices as an array, which Dask passes as it is rather than walking a list.
                    client.submit(compute_shard, spec, seed, shard, key=f"lisa-acq-shard-{tag}-{int(shard[0])}")
                    for shard in _shards(missing, size)
                ],
                with_results=True,
            )
            for future, lines in pending:
                ledger.add(lines)
                future.release()
        return ledger.finish()
    finally:
        ledger.close()


def campaign(
    model,
    controller="low",
    speed=6e-6,
    track_width=None,
    runs=1000,
    seed=1,
    results=None,
    client=None,
    shard_size=None,
    *,
    sigma_uc=None,
    confidence=None,
    jitter="platform",
    long_steps=True,
    system=None,
    threads=None,
    frame=None,
):
    """A single-scan campaign of the acquisition failure probability P_fail, as ``lisa-acq mc``.

    Every run draws the receiver from N(0, sigma_uc^2) per axis and scans once; P_fail counts
    the misses among the receivers inside R_uc = F sigma_uc.

    - ``model``: "hsm" (the Hard Sphere Model), "hsm-camera" (the HSM through the camera's
      windows) or "exact" (the four FMUs stepped by the master, ``system`` the single-scan
      system, default the bundled one).
    - ``controller``: "low" (50 mHz) or "mid" (250 mHz); ``speed``: gamma [rad/s];
      ``track_width``: D_t [rad], default the width for an analytical P_fail of 4.55 %;
      ``sigma_uc`` [rad], ``confidence`` F: default the IfpMirror's 14.5 urad and 3.44;
      ``jitter``: "platform", "frozen" (HSM only) or "none"; ``long_steps``: the exact model's
      long steps where the beam cannot come near the receiver (False: the base step throughout).
    - ``runs``, ``seed``: run i's seed is derived from ``seed`` and i alone.
    - ``results``: a JSON-lines file (the CLI's format) that the campaign resumes from and appends
      to; default a temporary file.
    - ``client``: a ``dask.distributed.Client``: the runs go to its workers in shards of
      ``shard_size`` runs (default about four shards per worker thread, at most 4096 runs), each
      computed in the worker's process. Without one, ``threads`` local threads (default all cores).

    Returns a :class:`Campaign`; the numbers are the same, bit for bit, however they were computed.
    """
    spec, runs, seed, threads = checked(model, controller, speed, track_width, runs, seed, shard_size,
                                        sigma_uc=sigma_uc, confidence=confidence, jitter=jitter,
                                        long_steps=long_steps, system=system, threads=threads)
    with tempfile.TemporaryDirectory(prefix="lisa-acq-") as scratch:
        path = Path(scratch) / "results.jsonl" if results is None else Path(results)
        if client is None:
            out = _native.campaign_local(_on_this_machine(spec), runs, seed, path, threads)
        else:
            out = _distributed(spec, runs, seed, path, client, shard_size)
    p, outside = out["p_fail"], out["outside"]
    return Campaign(
        p_fail=p["value"],
        interval=(p["low"], p["high"]),
        misses=p["successes"],
        inside=p["trials"],
        outside=outside["successes"],
        runs=outside["trials"],
        mean_time=out["mean_time"],
        records=table(out["records"], frame),
        computed=out["computed"],
        results=None if results is None else path,
    )
