# clothlab issue 8: paper-preset VAE on 64 px stacking; train (resumes from $W/<run>/last.pt),
# then build + eval (+ diagnose, normal) on a copy holding model.pt, all on the device.
# env: PH (phase tag), T (train seconds), LIM (seconds for the whole script)
set -u
export PYTHONPATH=$PWD/.gpu/site:$PWD/src PYTHONUNBUFFERED=1
W=/root/lsrp; mkdir -p $W
t0=$(date +%s); LIM=${LIM:-585}; PH=${PH:-1}
left() { echo $(( LIM - ($(date +%s) - t0) )); }
L=$OUT/log-p$PH.txt
nvidia-smi --query-gpu=name,memory.used --format=csv,noheader | tee -a $L
train() { timeout $T python3 -m clothlab.cli.main lsr train "$1" --epochs 500 --device cuda --threads 4 --quiet --preset paper --out $W/$2 >> $W/$2.train.log 2>&1; echo "$2 phase $PH exit $?" >> $W/$2.train.log; }
train .gpu/stack64 normal & train .gpu/stackhard64 hard & wait
echo "train wall $(( $(date +%s) - t0 )) s" | tee -a $L
for n in normal hard; do
  tail -3 $W/$n.train.log | tee -a $L
  python3 - $W/$n <<'PY' | tee -a $L
import json,sys
d=json.load(open(sys.argv[1]+'/model.json')); h=d['history'][-1]
print(sys.argv[1], 'epochs_done', d['epochs_done'], 'finished', d['finished'], 'seconds %.1f' % d['seconds'], 's/ep %.3f' % (d['seconds']/max(1,d['epochs_done'])), 'params', d['parameters'])
print({k:h[k] for k in ('recon','kl','action','loss','beta','dm','min_action','max_no_action')})
PY
  E=$W/ev$PH-$n; rm -rf $E; mkdir -p $E; cp $W/$n/model.json $E/
  if [ -f $W/$n/model.pt ]; then cp $W/$n/model.pt $E/; else
    python3 -c "import torch,sys; ck=torch.load(sys.argv[1],map_location='cpu',weights_only=True); torch.save(ck['model'],sys.argv[2])" $W/$n/last.pt $E/model.pt; fi
done
be() {  # build + eval one run
  n=$1; D=$2; E=$W/ev$PH-$n
  timeout $(( $(left) - 25 )) python3 -m clothlab.cli.main lsr build $E --device cuda --threads 4 --data $D --tau-range 0,20 > $E/build.log 2>&1
  rc=$?; echo "$n build 0,20 exit $rc" >> $E/build.log
  if [ $rc -ne 0 ] && [ $rc -ne 124 ] && [ $(left) -gt 60 ]; then
    timeout $(( $(left) - 25 )) python3 -m clothlab.cli.main lsr build $E --device cuda --threads 4 --data $D --tau-range 0,50 >> $E/build.log 2>&1
    echo "$n build 0,50 exit $?" >> $E/build.log; fi
  timeout $(( $(left) - 20 )) python3 -m clothlab.cli.main lsr eval $E --device cuda --threads 4 --data $D > $E/eval.log 2>&1
  echo "$n eval exit $?" >> $E/eval.log
}
( be normal .gpu/stack64; OMP_NUM_THREADS=8 timeout $(( $(left) - 12 )) python3 benchmarks/lsr_diagnose.py $W/ev$PH-normal --data .gpu/stack64 --json $W/ev$PH-normal/diagnose.json > $W/ev$PH-normal/diagnose.txt 2>&1; echo "diagnose exit $?" >> $W/ev$PH-normal/diagnose.txt ) &
be hard .gpu/stackhard64 &
wait
for n in normal hard; do E=ev$PH-$n; cp $W/$n.train.log $W/$E/train.log; tail -4 $W/$E/*.log $W/$E/diagnose.txt 2>/dev/null >> $L; tar -C $W --exclude=model.pt -cf $OUT/p$PH-$n.tar $E; done
echo "total wall $(( $(date +%s) - t0 )) s" | tee -a $L
ls -la $W $W/normal | tee -a $L
