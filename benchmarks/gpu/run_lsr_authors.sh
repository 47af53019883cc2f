#!/usr/bin/env bash
# Paper B's box stacking (normal and hard, 256 px, 2500 tuples each) trained with
# `lsr train --recipe authors` side by side on one GPU, resumable across calls.
#
#   carry: [".gpu/stack256", ".gpu/stackhard256"] (+ the run folders, when the machine was lost)
#   bash benchmarks/gpu/run_lsr_authors.sh SECONDS [EPOCHS] [PRECISION]
#
# The run folders live in $HOME/lsr-authors/{normal,hard} while the machine stays warm; if they
# are absent there but carried as .gpu/ra-normal, .gpu/ra-hard, training resumes from those.
# After SECONDS the trainings are stopped (each resumes from its last 10-epoch checkpoint) and
# the run folders are copied to $OUT/{normal,hard}.
set -u
SECONDS_LIMIT=${1:?seconds}; EPOCHS=${2:-500}; PREC=${3:-bf16}
export PYTHONPATH=$PWD/src PYTHONUNBUFFERED=1
nvidia-smi --query-gpu=name,memory.used,memory.total --format=csv,noheader
R=$HOME/lsr-authors; mkdir -p "$R"
declare -A DATA=([normal]=.gpu/stack256 [hard]=.gpu/stackhard256)
pids=()
for v in normal hard; do
  if [ ! -d "$R/$v" ] && [ -d ".gpu/ra-$v" ]; then cp -r ".gpu/ra-$v" "$R/$v"; fi
  timeout "$SECONDS_LIMIT" python3 -m clothlab.cli.main lsr train "${DATA[$v]}" --recipe authors \
    --epochs "$EPOCHS" --device cuda --threads 4 --precision "$PREC" --quiet --out "$R/$v" \
    > "$R/$v.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; echo "exit $?"; done
for v in normal hard; do
  mkdir -p "$OUT/$v"; cp "$R/$v"/* "$OUT/$v/" 2>/dev/null; cp "$R/$v.log" "$OUT/$v.log"
  python3 - "$R/$v/model.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
h = d["history"]
print(sys.argv[1], "epochs", d["epochs_done"], "s/epoch %.2f" % (d["seconds"] / max(1, len(h))),
      "finished", d["finished"])
for r in h[:: max(1, len(h) // 8)] + h[-1:]:
    print("  ", {k: round(r[k], 3) if isinstance(r[k], float) else r[k]
                 for k in ("epoch", "loss", "recon", "kl", "action", "dm", "min_action",
                           "max_no_action", "lr")})
PY
done
