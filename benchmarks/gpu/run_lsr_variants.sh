#!/usr/bin/env bash
# Several `lsr train` variants of one dataset side by side on one GPU, resumable across calls
# while the machine stays warm (ablations and seeds of the authors' recipe).
#
#   bash benchmarks/gpu/run_lsr_variants.sh SECONDS EPOCHS DATA NAME="ARGS" [NAME="ARGS" ...]
#   e.g. bash benchmarks/gpu/run_lsr_variants.sh 540 500 .gpu/stack256 \
#          fp32="--recipe authors --precision fp32" seed1="--recipe authors --seed 1"
#
# Every variant runs `clothlab lsr train DATA --epochs EPOCHS --device cuda --threads 4
# --precision bf16 ARGS --out $HOME/lsr-variants/NAME` (a later --precision in ARGS wins).
# After SECONDS the trainings are stopped (each resumes from its last 10-epoch checkpoint when
# the command is run again) and the run folders, less last.pt, are copied to $OUT/NAME.
set -u
SECONDS_LIMIT=${1:?seconds}; EPOCHS=${2:?epochs}; DATA=${3:?dataset folder}; shift 3
export PYTHONPATH=$PWD/src PYTHONUNBUFFERED=1
nvidia-smi --query-gpu=name,memory.used,memory.total --format=csv,noheader
R=$HOME/lsr-variants; mkdir -p "$R"
names=(); pids=()
for spec in "$@"; do
  name=${spec%%=*}; args=${spec#*=}; names+=("$name")
  # shellcheck disable=SC2086  # ARGS are meant to split into options
  timeout "$SECONDS_LIMIT" python3 -m clothlab.cli.main lsr train "$DATA" --epochs "$EPOCHS" \
    --device cuda --threads 4 --precision bf16 $args --quiet --out "$R/$name" \
    > "$R/$name.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; echo "exit $?"; done
for name in "${names[@]}"; do
  mkdir -p "$OUT/$name"
  find "$R/$name" -maxdepth 1 -type f ! -name last.pt -exec cp {} "$OUT/$name/" \;
  cp "$R/$name.log" "$OUT/$name.log"
  python3 - "$R/$name/model.json" <<'PY'
import json, sys
try:
    d = json.load(open(sys.argv[1]))
except OSError as e:
    sys.exit(f"{sys.argv[1]}: {e}")
h = d["history"]
print(sys.argv[1], "epochs", d["epochs_done"], "s/epoch %.2f" % (d["seconds"] / max(1, len(h))),
      "finished", d["finished"])
for r in h[-1:]:
    print("  ", {k: round(r[k], 3) if isinstance(r[k], float) else r[k]
                 for k in ("epoch", "loss", "recon", "kl", "action", "dm", "min_action",
                           "max_no_action", "lr")})
PY
done
