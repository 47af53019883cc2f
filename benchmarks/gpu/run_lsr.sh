# LSR training on the GPU machine (see prepare.sh); EP epochs, three or four runs side by side;
# XA: extra `lsr train` arguments for every run (e.g. XA="--beta 0.125 --gamma 6.25");
# RUNS: which stacking runs (default "normal hard noaction")
export PYTHONPATH=$PWD/.gpu/site:$PWD/src PYTHONUNBUFFERED=1
EP=${EP:-200}
mkdir -p $OUT/runs
nvidia-smi --query-gpu=name --format=csv,noheader
T=${T:-360}  # seconds per run
run() { timeout $T python3 -m clothlab.cli.main lsr train "$1" --epochs $EP --device cuda --threads 4 --quiet $3 ${XA:-} --out $OUT/runs/$2 > /tmp/$2.log 2>&1; echo "$2 exit $?" >> /tmp/$2.log; }
start=$(date +%s)
RUNS=${RUNS:-normal hard noaction}  # which of the three stacking runs to train
case " $RUNS " in *" normal "*) run .gpu/stack64 normal "" & ;; esac
case " $RUNS " in *" hard "*) run .gpu/stackhard64 hard "" & ;; esac
case " $RUNS " in *" noaction "*) run .gpu/stack64 noaction --no-action-term & ;; esac
# the simulated folding set, if carried (prepare.sh copies data/lsr-fold/data there), EPF epochs
[ -d .gpu/fold64 ] && [ -z "$NOFOLD" ] && EP=${EPF:-500} run .gpu/fold64 folding "--latent 16" &
wait
echo "wall $(( $(date +%s) - start )) s"
for d in $OUT/runs/*/; do [ -f $d/model.pt ] && rm -f $d/last.pt; ls -la $d; done
for n in normal hard noaction folding; do [ -f /tmp/$n.log ] || continue; echo "== $n"; tail -5 /tmp/$n.log; done > $OUT/runs/train.log
cat $OUT/runs/train.log
# one file per run (the device returns at most 8 files, each under ~16 MB)
for d in $OUT/runs/*/; do n=$(basename $d); cp $OUT/runs/train.log $d/; tar -C $OUT/runs -cf $OUT/$n.tar $n; done
rm -rf $OUT/runs
