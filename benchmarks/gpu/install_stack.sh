#!/usr/bin/env bash
# Sourced by the run_*.sh scripts on the GPU machine: installs the robot stack carried in the
# five earlier calls ($HOME/wp, see prepare_trials.sh) and .gpu/t6 (this call), seeds Warp's
# kernel cache with .gpu/t6/wcache if there is one (CPU kernels compiled here: the machine then
# compiles only its CUDA kernels), and sets PYTHONPATH. Needs $L (the log) and log().
REPO=$PWD
if python3 -c "import warp, newton, pinocchio, mink, mujoco, ruckig, dm_control" 2> /dev/null; then
  log "the stack is installed already (a warm machine)"
else
  mkdir -p "$HOME/wp" && cp .gpu/t6/*.whl .gpu/t6/*.tgz "$HOME/wp/" && cd "$HOME/wp" \
    || { log "install: cannot copy .gpu/t6 (was it carried?)"; return 1 2> /dev/null || exit 1; }
  # the parts stay: a failed install can be retried on the same machine
  cat warp.part.* > warp_lang-1.19.0-py3-none-manylinux_2_28_x86_64.whl \
    || { log "install: the warp parts of the five earlier calls are missing"; return 1 2> /dev/null || exit 1; }
  python3 -m pip install -q --no-index --no-deps --no-compile ./*.whl > pip.log 2>&1; pip_rc=$?
  tail -3 pip.log | tee -a "$L"
  P=$(python3 -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")
  tar -C "$P" -xzf dm_control.tgz && mkdir -p "$P/cmeel.prefix" && tar -C "$P/cmeel.prefix" -xzf panda.tgz
  tar_rc=$?
  if [ $pip_rc != 0 ] || [ $tar_rc != 0 ]; then
    log "install failed (pip $pip_rc, tar $tar_rc)"; cd "$REPO"; return 1 2> /dev/null || exit 1
  fi
fi
if [ -d $REPO/.gpu/t6/wcache ] && [ ! -d $HOME/.cache/warp ]; then mkdir -p $HOME/.cache/warp && cp -r $REPO/.gpu/t6/wcache/* $HOME/.cache/warp/; fi
cd $REPO; export PYTHONPATH=$REPO/src:$REPO/benchmarks
log "installed"; nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee -a $L
