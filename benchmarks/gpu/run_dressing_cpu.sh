#!/usr/bin/env bash
# Five-trial Task 3 runs on the lent machine's CPU cores (issue 5): one process per trial.
# A dressing trial takes 10-60 min on one core, so the runs are started in their own process
# session (they outlive this call while the machine stays held) and later calls of
# collect_dressing_cpu.sh copy the finished trials back. Installs the robot stack carried in five
# earlier calls (prepare_trials.sh) plus .gpu/t6, as run_trials.sh does.
#   RUNS="dressing-camera:sh:ft dressing-camera:bh:fd:2 dressing-camera:bh:pg2:4:2,3,4,5 ..."
#   STRATEGY:HEAD:START[:WORKERS[:ONLY]] each (WORKERS: trial processes of that run, default
#   $WORKERS or 5; ONLY: `protocol run --only`, the trials this machine runs, e.g. while the
#   development machine runs the others)
#   WAIT=S  seconds to wait (collecting) before this call returns
#   ARGS="…"  more `protocol run` options for every run (e.g. --snapshot-every 0.5)
#   A run folder under .gpu/t6/seed/NAME (NAME = STRATEGY-HEAD-START: its run.json and finished
#   trials' result.json) is copied in first, so the run resumes it and runs only the rest.
set -u
export PYTHONUNBUFFERED=1 OMP_NUM_THREADS=1
REPO=$PWD; L=$OUT/log.txt; t0=$(date +%s)
log() { echo "[$(( $(date +%s) - t0 )) s] $*" | tee -a $L; }
if pgrep -f "clothlab.cli.main protocol run" >/dev/null; then
  log "runs are going: not started again (collect_dressing_cpu.sh collects them)"; exit 1
fi
if [ ! -f $HOME/wp/.installed ]; then
  mkdir -p $HOME/wp && find .gpu/t6 -maxdepth 1 -type f -exec cp {} $HOME/wp/ \; && cd $HOME/wp || exit 1
  cat warp.part.* > warp_lang-1.19.0-py3-none-manylinux_2_28_x86_64.whl && rm warp.part.* || exit 1
  python3 -m pip install -q --no-index --no-deps --no-compile ./*.whl 2>&1 | tail -3 | tee -a $L
  P=$(python3 -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")
  tar -C $P -xzf dm_control.tgz && mkdir -p $P/cmeel.prefix && tar -C $P/cmeel.prefix -xzf panda.tgz
  touch $HOME/wp/.installed
fi
# the code as it was at the launch: later calls replace the working tree's copy
rm -rf /tmp/cl && mkdir -p /tmp/cl /tmp/runs && cp -r $REPO/src /tmp/cl/ && cd /tmp/cl
log "installed; $(OMP_NUM_THREADS= nproc) cores"
PYTHONPATH=/tmp/cl/src python3 -c "import warp, newton, mujoco, mink, pinocchio, ruckig, dm_control.mjcf; from clothlab.robots.assets import robots_dir; print('imports ok', warp.__version__, newton.__version__, robots_dir())" 2>&1 | grep -v "^Warp" | tee -a $L
for spec in ${RUNS}; do
  IFS=: read -r strategy head start workers only <<< "$spec"
  name=$strategy-$head-$start
  [ -d $REPO/.gpu/t6/seed/$name ] && cp -r $REPO/.gpu/t6/seed/$name /tmp/runs/ && log "seeded $name"
  PYTHONPATH=/tmp/cl/src setsid nohup python3 -m clothlab.cli.main protocol run dressing \
    --strategy $strategy --head $head --start $start --trials 5 --workers ${workers:-${WORKERS:-5}} ${only:+--only $only} --quiet ${ARGS:-} \
    --out /tmp/runs/$name > /tmp/runs/$name.log 2>&1 < /dev/null &
  log "started $name"
done
cd $REPO && WAIT=${WAIT:-300} bash benchmarks/gpu/collect_dressing_cpu.sh
