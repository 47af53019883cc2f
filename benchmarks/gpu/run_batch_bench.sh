#!/usr/bin/env bash
# Batched-world throughput on the GPU machine (issue 9): installs the robot stack carried in five
# earlier calls (prepare_trials.sh; the last part, .gpu/t6, travels with this call), then
#   1. the batched harness rows at each preset in PRESETS (default "default coarse") and the
#      world counts in WORLDS (default "16,64,256,1024"), the bare-VBD ceilings in the same run;
#      (SCEN: the scenarios; HARGS: more harness arguments, e.g. --gated; TAG: a file-name suffix);
#   2. the batched frame kernel by kernel (folded_frame_kernels.py) for each K in KERNELS
#      (default "flat:256 folded:256": the towel lying flat or folded, 256 worlds, coarse).
# Results: $OUT/harness-cuda-<preset>.json, $OUT/kernels-<K>.json, $OUT/log.txt.
set -u
export PYTHONUNBUFFERED=1 OMP_NUM_THREADS=1
L=$OUT/log.txt; t0=$(date +%s)
log() { echo "[$(( $(date +%s) - t0 )) s] $*" | tee -a $L; }
source benchmarks/gpu/install_stack.sh || exit 1
for p in ${PRESETS:-default coarse}; do
  log "harness $p: start"
  timeout ${LIM:-240} python3 benchmarks/harness.py --device cuda --scenarios ${SCEN:-towel-batch,towel-panda-batch} \
    --presets $p --worlds ${WORLDS:-16,64,256,1024} --seconds 3 ${HARGS:-} --out $OUT/harness-cuda-$p${TAG:-}.json 2>&1 \
    | grep -v "^Warp" | tail -14 | tee -a $L
  log "harness $p: exit ${PIPESTATUS[0]}"
done
for k in ${KERNELS-flat:256 folded:256}; do
  start=${k%%:*}; w=${k##*:}; flag=""; [ "$start" = flat ] && flag="--flat"
  log "kernels $k: start"
  timeout ${KLIM:-120} python3 benchmarks/folded_frame_kernels.py --device cuda --worlds $w $flag \
    --frames ${FRAMES:-30} --out $OUT/kernels-$start-$w.json 2>&1 | grep -v "^Warp" | head -14 | tee -a $L
done
log "done"
