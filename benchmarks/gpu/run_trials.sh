#!/usr/bin/env bash
# Whole towel-fold protocol trials as batched worlds on the GPU machine (issue 9): installs the
# robot stack carried in five earlier calls (prepare_trials.sh) plus .gpu/t6, then times
# `clothlab protocol run towel --start pg2 --trials N --batch N --device cuda` for each N in NS
# (default "2 4"), one after another, each under its own time limit. Results: $OUT/bN/ (run
# folders without videos and recordings), $OUT/log.txt with the wall time of every batch.
set -u
export PYTHONUNBUFFERED=1 OMP_NUM_THREADS=1
REPO=$PWD; L=$OUT/log.txt; t0=$(date +%s)
log() { echo "[$(( $(date +%s) - t0 )) s] $*" | tee -a $L; }
mkdir -p $HOME/wp && cp .gpu/t6/*.whl .gpu/t6/*.tgz $HOME/wp/ && cd $HOME/wp || exit 1
ls | tee -a $L
cat warp.part.* > warp_lang-1.19.0-py3-none-manylinux_2_28_x86_64.whl && rm warp.part.* || exit 1
python3 -m pip install -q --no-index --no-deps --no-compile ./*.whl 2>&1 | tail -3 | tee -a $L
P=$(python3 -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")
tar -C $P -xzf dm_control.tgz && mkdir -p $P/cmeel.prefix && tar -C $P/cmeel.prefix -xzf panda.tgz
cd $REPO; export PYTHONPATH=$REPO/src
log "installed"; nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee -a $L
python3 -c "import warp, newton, mujoco, mink, pinocchio, ruckig, dm_control.mjcf; from clothlab.robots.assets import robots_dir; print('imports ok', warp.__version__, newton.__version__, robots_dir())" 2>&1 | grep -v "^Warp" | tee -a $L
for N in ${NS:-2 4}; do
  lim=${LIM:-300}
  log "batch $N: start (limit $lim s)"
  s=$(date +%s)
  timeout $lim python3 -m clothlab.cli.main protocol run towel --start pg2 --trials $N --batch $N \
    --device cuda --preset coarse --quiet --out /tmp/b$N > /tmp/b$N.log 2>&1
  rc=$?; log "batch $N: exit $rc, wall $(( $(date +%s) - s )) s"
  grep -v "^Warp" /tmp/b$N.log | tail -15 | tee -a $L
  mkdir -p $OUT/b$N && (cd /tmp/b$N && find . -name "*.json" -o -name "*.md" | tar -cf - -T - | tar -C $OUT/b$N -xf -)
done
log "done"
