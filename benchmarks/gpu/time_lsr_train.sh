# Steady-state seconds per epoch of `lsr train` at 256 px on the GPU machine, with and without
# cuDNN autotuning: 2- and 6-epoch runs, the difference is 4 epochs past the warm-up.
# carry [".gpu/stack256"] (clothlab lsr dataset stacking --pairs 2500 --image-size 256 --out .gpu/stack256)
set -u; export PYTHONUNBUFFERED=1 PYTHONPATH=$PWD/src
A="lsr train .gpu/stack256 --beta 2 --gamma 100 --device cuda --threads 8 --quiet"
for v in bench nobench; do for e in 2 6; do
python3 - $v $e <<PY
import sys, contextlib, json
import clothlab.analysis.lsr.train as t
if sys.argv[1] == "nobench": t._cudnn_autotune = lambda d: contextlib.nullcontext()
from clothlab.cli.main import main
try: main("$A --epochs {} --out /tmp/t_{}_{}".format(sys.argv[2], sys.argv[1], sys.argv[2]).split())
except SystemExit: pass
d = json.load(open("/tmp/t_{}_{}/model.json".format(sys.argv[1], sys.argv[2])))
print(sys.argv[1], sys.argv[2], "seconds %.2f" % d["seconds"], flush=True)
PY
done; done 2>&1 | grep -v Warning | tee $OUT/t2.txt
