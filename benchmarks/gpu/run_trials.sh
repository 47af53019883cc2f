#!/usr/bin/env bash
# Whole towel-fold protocol trials as batched worlds on the GPU machine (issue 9): installs the
# robot stack (install_stack.sh), then times
#   clothlab protocol run towel --start pg2 --trials T --batch B --workers W --device cuda
# for each T:B:W in RUNS (default "2:2:1 4:4:1"), one after another, each under its own time
# limit (LIM, default 300 s): W groups of B worlds at once, one process each, sharing the card.
# PYSPY=K samples run K's processes with py-spy (if carried as a wheel) into
# $OUT/pyspy.raw. TRIAL: the sub-task's arguments (default "towel --start pg2 --preset coarse");
# DEVICE (default cuda) and SKIP_INSTALL=1 try the script on this machine's CPU.
# Results: $OUT/rK-score_sheet.json (run K's score sheet), $OUT/log.txt with every run's wall
# and its trials' outcomes and wall times.
set -u
export PYTHONUNBUFFERED=1 OMP_NUM_THREADS=1
L=$OUT/log.txt; t0=$(date +%s)
log() { echo "[$(( $(date +%s) - t0 )) s] $*" | tee -a $L; }
[ "${SKIP_INSTALL:-0}" = 1 ] || source benchmarks/gpu/install_stack.sh || exit 1
python3 -c "import warp, newton, mujoco, mink, pinocchio, ruckig, dm_control.mjcf; from clothlab.robots.assets import robots_dir; print('imports ok', warp.__version__, newton.__version__, robots_dir())" 2>&1 | grep -v "^Warp" | tee -a $L
k=0
for run in ${RUNS:-2:2:1 4:4:1}; do
  IFS=: read -r T B W <<< "$run"; k=$((k + 1)); lim=${LIM:-300}
  if [ -z "${W:-}" ] || [ "${B:-1}" -lt 2 ]; then
    log "run $k: '$run' is not T:B:W with a batch B of at least 2 (--device needs one): skipped"; continue
  fi
  log "run $k: $T trials, batch $B, $W workers: start (limit $lim s)"
  s=$(date +%s)
  rm -rf /tmp/r$k
  cmd=(timeout "$lim" python3 -m clothlab.cli.main protocol run ${TRIAL:-towel --start pg2 --preset coarse}
       --trials "$T" --batch "$B" --workers "$W" --device "${DEVICE:-cuda}" --quiet --out /tmp/r$k)
  if [ "${PYSPY:-0}" = $k ] && command -v py-spy > /dev/null; then
    # py-spy starts the run itself and follows python3 and its worker processes to the end
    py-spy record --subprocesses -r 20 --format raw -o "$OUT/pyspy.raw" -- "${cmd[@]}" > /tmp/r$k.log 2>&1
  else
    "${cmd[@]}" > /tmp/r$k.log 2>&1
  fi
  rc=$?
  log "run $k: exit $rc, wall $(( $(date +%s) - s )) s"
  grep -v "^Warp" /tmp/r$k.log | tail -6 | tee -a $L
  python3 - /tmp/r$k <<'PY' 2>&1 | tee -a $L
import json, sys, pathlib
rs = [json.loads(p.read_text()) for p in sorted(pathlib.Path(sys.argv[1]).glob("trials/*/result.json"))]
print(f"  {len(rs)} trials finished; wall times [s]: {[round(r['wall_time_s']) for r in rs]}")
for r in rs:
    s = r["segments"]
    print("  trial", r["trial"], [g["phases"] for g in s], [g["measurements"].get("area_after_m2") for g in s])
PY
  cp /tmp/r$k/score_sheet.json $OUT/r$k-score_sheet.json 2>/dev/null
done
log "done"
