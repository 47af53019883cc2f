#!/usr/bin/env bash
# Paper E's Siamese mapping models on box stacking (normal and hard, 256 px, 2500 tuples each):
# train them side by side on one GPU, then build each roadmap and evaluate it there.
#
#   carry: [".gpu/stack256", ".gpu/stackhard256"]
#   bash benchmarks/gpu/run_lsr_siamese.sh TRAIN_SECONDS EPOCHS [NAME="ARGS" ...]
#
# Default variants (ARGS go to `clothlab lsr train DATA --model siamese --epochs EPOCHS
# --device cuda --threads 2 --precision bf16`):
#   ce-shallow  --preset shallow --objective ntxent   (Paper E's CE-Siamese)
#   ce-tiny     --preset authors --objective ntxent   (the NT-Xent loss on the authors' encoder)
#   pc-shallow  --preset shallow --dm-fixed 0.5       (Paper E's PC-Siamese)
# each on both sets (NAME-normal, NAME-hard). Then per run: `lsr build RUN --data DATA --device
# cuda --tau-range 0,4 --strategy exhaustive` and `lsr eval RUN --data DATA --device cuda`.
# The run folders, less last.pt, are copied to $OUT/NAME-SET; a summary is printed last.
set -u
TRAIN_SECONDS=${1:?train seconds}; EPOCHS=${2:?epochs}; shift 2
export PYTHONPATH=$PWD/src PYTHONUNBUFFERED=1 OMP_NUM_THREADS=2
nvidia-smi --query-gpu=name,memory.used,memory.total --format=csv,noheader
R=$HOME/lsr-siamese; mkdir -p "$R"
specs=("$@")
[ ${#specs[@]} -eq 0 ] && specs=("ce-shallow=--preset shallow --objective ntxent"
  "ce-tiny=--preset authors --objective ntxent" "pc-shallow=--preset shallow --dm-fixed 0.5")
declare -A DATA=([normal]=.gpu/stack256 [hard]=.gpu/stackhard256)
names=(); pids=()
for spec in "${specs[@]}"; do
  for set in normal hard; do
    name=${spec%%=*}-$set; args=${spec#*=}; names+=("$name")
    # shellcheck disable=SC2086  # ARGS are meant to split into options
    timeout "$TRAIN_SECONDS" python3 -m clothlab.cli.main lsr train "${DATA[$set]}" --model siamese \
      --epochs "$EPOCHS" --device cuda --threads 2 --precision bf16 $args --quiet \
      --out "$R/$name" > "$R/$name.log" 2>&1 &
    pids+=($!)
  done
done
for p in "${pids[@]}"; do wait "$p"; done
echo "trained in ${SECONDS} s"
pids=()
for name in "${names[@]}"; do
  set=${name##*-}
  (python3 -m clothlab.cli.main lsr build "$R/$name" --data "${DATA[$set]}" --device cuda \
     --tau-range 0,4 --strategy exhaustive --threads 2 &&
   python3 -m clothlab.cli.main lsr eval "$R/$name" --data "${DATA[$set]}" --device cuda \
     --threads 2) >> "$R/$name.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
echo "built and evaluated at ${SECONDS} s"
for name in "${names[@]}"; do
  mkdir -p "$OUT/$name"
  find "$R/$name" -maxdepth 1 -type f ! -name last.pt -exec cp {} "$OUT/$name/" \;
  cp "$R/$name.log" "$OUT/$name.log"
  echo "== $name: $(grep -v '^Warp' "$R/$name.log" | tail -3 | tr '\n' ' ')"
done
