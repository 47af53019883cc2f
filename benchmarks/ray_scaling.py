"""Ray scaling: the textile ``--quick`` collection with local × 1, ray × 1 and ray × 2 workers.

Each configuration collects the samples ``clothlab textile collect --quick`` would (one per
studied class, :func:`clothlab.textile.collect.quick_cfg`) into a fresh temporary folder and is
timed twice: ``wall_s`` as a user sees it (for Ray, starting the local instance included) and
``run_s`` the collection alone (Ray already up). Reported: samples/s of both, and the speed-up
of ray × 2 over ray × 1 and over local × 1 (target: ≥ 1.7× on ``run_s`` with 2 free cores).
Needs Ray (``make ray``) and otherwise idle CPUs.

Usage: ``python benchmarks/ray_scaling.py [--reps 2] [--out DIR]``; writes
``benchmarks/results/ray_scaling-<host>.json`` and prints a table.
"""

from __future__ import annotations

import argparse
import json
import socket
import tempfile
import time
from dataclasses import replace
from pathlib import Path

RESULTS = Path(__file__).parent / "results"
CONFIGS = (("local", 1), ("ray", 1), ("ray", 2))


def bench(executor: str, workers: int, reps: int, which: tuple = ("quick", ("all",))) -> dict:
    """Collect the samples once with ``executor`` × ``workers``; times and rates.

    ``which`` is ``(sample set, classes or sample ids)`` (default: what ``--quick`` collects).
    """
    from clothlab.platform.executors import get_executor
    from clothlab.textile.collect import collect, quick_cfg
    from clothlab.textile.samples import select_samples

    cfg = replace(quick_cfg(), reps=reps)
    samples = select_samples(which[0], list(which[1]))
    t0 = time.perf_counter()
    # Ray: start the local instance here; the collection's executor finds it and reuses it
    with get_executor(executor, workers):
        t1 = time.perf_counter()
        with tempfile.TemporaryDirectory(prefix="ray-scaling-") as tmp:
            collect(Path(tmp), samples, cfg, workers=workers, show_progress=False,
                    executor=executor)  # fmt: skip
            t2 = time.perf_counter()
    n = len(samples)
    return {
        "executor": executor,
        "workers": workers,
        "samples": n,
        "sample_set": which[0],
        "which": list(which[1]),
        "reps": reps,
        "startup_s": t1 - t0,
        "run_s": t2 - t1,
        "wall_s": t2 - t0,
        "samples_per_s": n / (t2 - t1),
        "samples_per_s_with_startup": n / (t2 - t0),
    }


def speedups(rows: list[dict]) -> dict:
    """ray × 2 over ray × 1 and over local × 1, on run time and on wall time."""
    by = {(r["executor"], r["workers"]): r for r in rows}
    top = by[("ray", 2)]
    return {
        f"ray2_over_{name}{suffix}": top[key] / by[base][key]
        for name, base in (("ray1", ("ray", 1)), ("local1", ("local", 1)))
        for suffix, key in (("", "samples_per_s"), ("_with_startup", "samples_per_s_with_startup"))
    }


def main() -> None:
    """Run every configuration and write the JSON."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--reps", type=int, default=2, help="pulls and twists per sample (2)")
    p.add_argument("--out", type=Path, default=RESULTS, help="results folder")
    p.add_argument(
        "--set",
        default="quick",
        help="sample set (quick: one per class, the "
        "default; its classes differ up to 20x in cost, which caps 2 workers' gain)",
    )
    p.add_argument(
        "--which",
        default="all",
        help="classes or sample ids of the set, "
        "comma-separated (all); one class gives jobs of equal cost",
    )
    p.add_argument("--tag", default="", help="suffix of the results file name")
    a = p.parse_args()
    from clothlab.platform.provenance import provenance

    which = (a.set, tuple(a.which.split(",")))
    rows = [bench(e, w, a.reps, which) for e, w in CONFIGS]
    gains = speedups(rows)
    a.out.mkdir(parents=True, exist_ok=True)
    path = a.out / f"ray_scaling-{socket.gethostname()}{a.tag}.json"
    path.write_text(json.dumps({"benchmark": "ray_scaling", "rows": rows, "speedups": gains,
                                "provenance": provenance()}, indent=2) + "\n")  # fmt: skip
    print(f"{'executor':<10} {'workers':>7} {'startup':>9} {'run':>9} {'samples/s':>10} "
          f"{'with startup':>13}")  # fmt: skip
    for r in rows:
        print(f"{r['executor']:<10} {r['workers']:>7} {r['startup_s']:>7.1f} s "
              f"{r['run_s']:>7.1f} s {r['samples_per_s']:>10.3f} "
              f"{r['samples_per_s_with_startup']:>13.3f}")  # fmt: skip
    for name, value in gains.items():
        print(f"speed-up {name}: {value:.2f}×")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
