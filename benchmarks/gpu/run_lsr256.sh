#!/usr/bin/env bash
# clothlab issue 8: Paper B's 256 px on normal box stacking (cpu preset, Paper B's β 2 / γ 100,
# which are also clothlab's defaults at 256 px), trained, built, evaluated and diagnosed on the
# device. Data: .gpu/stack256 (clothlab lsr dataset stacking --pairs 2500 --image-size 256
# --out .gpu/stack256, 9 MB), carried. Work dir /root/lsr256 survives while the machine is warm.
# Phase 1 (PH=1) times 3 epochs (probe) and picks the epoch count that fits BUDGET training
# seconds over all calls: 500 if it fits, else min(500, a multiple of 50) if >= 400 fit, else
# 200 if that fits, else a multiple of 10. Every phase then resumes training (last.pt); when the
# rest cannot also leave RES seconds for build + eval + diagnose in this call, it stops the
# trainer right after a checkpoint (every 10 epochs) before the call's limit LIM. Once training
# is finished and time is left: lsr build (--tau-range 0,20, then 0,50 if that fails), then
# lsr eval and benchmarks/lsr_diagnose.py side by side. Results: $OUT/log-pPH.txt and
# $OUT/lsr256-pPH.tar (run folder without last.pt, logs).
# env: PH (phase tag), LIM (seconds for this script, default 585), BUDGET (training seconds in
# all, default 700), RES (seconds kept for build + eval + diagnose, default 210)
set -u
export PYTHONPATH=$PWD/src PYTHONUNBUFFERED=1
D=.gpu/stack256; W=/root/lsr256; R=$W/run; mkdir -p $W
t0=$(date +%s); LIM=${LIM:-585}; PH=${PH:-1}; RES=${RES:-210}; BUDGET=${BUDGET:-700}
left() { echo $(( LIM - ($(date +%s) - t0) )); }
L=$OUT/log-p$PH.txt
log() { echo "[$(( $(date +%s) - t0 )) s] $*" | tee -a $L; }
CLI="python3 -m clothlab.cli.main lsr"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee -a $L
python3 -c "import torch,cv2,networkx,tqdm,numpy,scipy,sklearn; print('torch',torch.__version__,'cv2',cv2.__version__,'nx',networkx.__version__,'numpy',numpy.__version__)" 2>&1 | tee -a $L
if [ ! -f $W/epochs ]; then
  if [ "$PH" != 1 ] && [ -z "${FRESH:-}" ]; then log "phase $PH on a fresh machine: nothing to resume, stop"; exit 3; fi
  timeout 150 $CLI train $D --epochs 3 --beta 2 --gamma 100 --device cuda --threads 8 --quiet --out $W/probe > $W/probe.log 2>&1
  echo "probe exit $?" >> $W/probe.log; cat $W/probe.log | tee -a $L
  python3 - $W $BUDGET <<'PY' 2>&1 | tee -a $L
import json, sys
w, budget = sys.argv[1], float(sys.argv[2])
d = json.load(open(w + '/probe/model.json'))
s = d['seconds'] / d['epochs_done']
fit = int(budget / (1.03 * s))
n = 500 if fit >= 500 else (fit // 50 * 50 if fit >= 400 else (200 if fit >= 200 else fit // 10 * 10))
open(w + '/epochs', 'w').write(str(n)); open(w + '/spe', 'w').write('%.4f' % (1.03 * s))
print('probe: %d epochs in %.2f s of epochs, %.3f s/epoch, per epoch %s; %d fit in %g s -> %d epochs; beta %g gamma %g params %d'
      % (d['epochs_done'], d['seconds'], s, [round(h['recon'], 1) for h in d['history']], fit, budget, n,
         d['cfg']['beta_max'], d['cfg']['gamma'], d['parameters']))
PY
fi
EP=$(cat $W/epochs); SPE=$(cat $W/spe)
log "phase $PH: epochs $EP, s/epoch (x1.03) $SPE, left $(left) s"
# train (resume), stopping after a checkpoint when the next would run into the limit
python3 - "$R" "$EP" "$SPE" "$(left)" "$RES" "$W/train.log" $CLI train $D --epochs $EP --beta 2 --gamma 100 --device cuda --threads 8 --quiet --out $R <<'PY' 2>&1 | tee -a $L
import json, os, subprocess, sys, time
run, ep, spe, left, res, logf = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]), sys.argv[6]
cmd = sys.argv[7:]
t0 = time.time()
def done():
    try:
        d = json.load(open(run + '/model.json')); return d['epochs_done'], d['finished']
    except Exception:
        return 0, False
e, fin = done()
if fin:
    print('already finished'); sys.exit(0)
need = (ep - e) * spe + 20
keep = res if need + res <= left else 20  # finish and evaluate in this call, or train as far as possible
print(f'epochs done {e}; {need:.0f} s needed, {left:.0f} s left: keep {keep:.0f} s', flush=True)
p = subprocess.Popen(cmd, stdout=open(logf, 'a'), stderr=subprocess.STDOUT)
last = e
while p.poll() is None:
    time.sleep(1.0)
    e, fin = done()
    rest = left - (time.time() - t0)
    nxt = min(10, ep - e)
    hard = max(10.0, keep - 55)  # never later than this, checkpoint or not
    if rest < hard or (e != last and rest < keep + nxt * spe + 5):
        p.terminate(); p.wait(); print(f'stopped after epoch {e}, {rest:.0f} s left', flush=True); break
    last = e
print('trainer exit', p.returncode, 'after %.0f s' % (time.time() - t0), flush=True)
PY
tail -3 $W/train.log | tee -a $L
python3 - $R <<'PY' 2>&1 | tee -a $L
import json, sys
d = json.load(open(sys.argv[1] + '/model.json')); h = d['history'][-1]
print('run epochs_done', d['epochs_done'], 'finished', d['finished'], 'seconds %.1f' % d['seconds'],
      's/ep %.3f' % (d['seconds'] / max(1, d['epochs_done'])), 'params', d['parameters'])
print({k: h[k] for k in ('epoch', 'recon', 'kl', 'action', 'loss', 'beta', 'dm', 'min_action', 'max_no_action')})
PY
FIN=$(python3 -c "import json; print(int(json.load(open('$R/model.json'))['finished']))" 2>/dev/null || echo 0)
if [ "$FIN" = 1 ] && [ ! -f $R/eval.json ] && [ $(left) -gt 100 ]; then
  log "build"
  timeout $(( $(left) - 60 )) $CLI build $R --device cuda --threads 8 --data $D --tau-range 0,20 > $W/build.log 2>&1
  rc=$?; echo "build 0,20 exit $rc" >> $W/build.log
  if [ $rc -ne 0 ] && [ $rc -ne 124 ] && [ $(left) -gt 90 ]; then
    timeout $(( $(left) - 60 )) $CLI build $R --device cuda --threads 8 --data $D --tau-range 0,50 >> $W/build.log 2>&1
    echo "build 0,50 exit $?" >> $W/build.log; fi
  tail -4 $W/build.log | tee -a $L
  log "eval + diagnose"
  timeout $(( $(left) - 15 )) $CLI eval $R --device cuda --threads 4 --data $D > $W/eval.log 2>&1 &
  OMP_NUM_THREADS=8 timeout $(( $(left) - 15 )) python3 benchmarks/lsr_diagnose.py $R --data $D --json $W/diagnose.json > $W/diagnose.txt 2>&1 &
  wait
  tail -3 $W/eval.log | tee -a $L; cat $R/eval.md 2>/dev/null | tee -a $L; cat $W/diagnose.txt | tee -a $L
fi
log "pack"
rm -rf $W/pack; mkdir -p $W/pack/lsr256
cp $W/*.log $W/diagnose.* $W/pack/lsr256/ 2>/dev/null
cp $W/probe/model.json $W/pack/lsr256/probe-model.json 2>/dev/null
(cd $R && cp -r $(ls | grep -v '^last.pt$') $W/pack/lsr256/) 2>/dev/null
tar -C $W/pack -cf $OUT/lsr256-p$PH.tar lsr256
if [ $(stat -c %s $OUT/lsr256-p$PH.tar) -gt 16000000 ]; then  # 16 MiB a file comes back
  rm -f $OUT/lsr256-p$PH.tar; tar -C $W/pack --exclude=model.pt -cf $OUT/lsr256-p$PH.tar lsr256
  [ -f $R/model.pt ] && [ $(stat -c %s $R/model.pt) -lt 16000000 ] && cp $R/model.pt $OUT/model.pt; fi
ls -la $W/pack/lsr256 $OUT | tee -a $L
log "end, left $(left) s"
