"""Per-epoch wall times of `lsr train` (256 px stacking, β 2, γ 100) in fp32 and bf16 on CUDA.

Each precision trains EPOCHS epochs in this process with ``_epoch`` wrapped by a timer (an epoch
ends with a device-to-host copy, so its time is the card's); prints the median of the epochs after
the first two (cuDNN autotuning, allocation) and the last epoch's losses.
Usage (on the GPU machine): python3 benchmarks/gpu/time_lsr_epochs.py DATA EPOCHS OUT.json
"""

import json
import sys
import time
from pathlib import Path

import numpy as np

import clothlab.analysis.lsr.train as t
from clothlab.analysis.lsr.jobs import train_job

data, epochs, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
real, times, rows = t._epoch, [], {}


def timed(*a, **k):
    t0 = time.perf_counter()
    r = real(*a, **k)
    times.append(time.perf_counter() - t0)
    return r


t._epoch = timed
for precision in ("fp32", "bf16", "fp32"):
    times.clear()
    run = f"/tmp/e_{precision}_{len(rows)}"
    train_job(data, run, epochs=epochs, beta_max=2.0, gamma=100.0, device="cuda", threads=8,
              precision=precision, resume=False, progress=False)  # fmt: skip
    last = json.loads(Path(run, "model.json").read_text())["history"][-1]
    key = f"{precision}-{len(rows)}"
    rows[key] = {
        "epoch_s": times[:], "median_s": float(np.median(times[2:])),
        "last": {k: last[k] for k in ("recon", "kl", "action", "dm")},
    }  # fmt: skip
    print(key, f"median s/epoch {np.median(times[2:]):.3f}", [round(x, 2) for x in times],
          {k: round(v, 3) for k, v in rows[key]["last"].items()}, flush=True)  # fmt: skip
Path(out).write_text(json.dumps(rows, indent=1))
