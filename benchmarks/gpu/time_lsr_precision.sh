#!/usr/bin/env bash
# Steady-state seconds per epoch of `lsr train` at 256 px on the GPU machine in fp32 and in bf16
# (`--precision bf16`: bfloat16 autocast and channels-last): 2- and 6-epoch runs of each, the
# difference is 4 epochs past the warm-up; the 6-epoch runs' losses side by side.
# carry [".gpu/stack256"] (clothlab lsr dataset stacking --pairs 2500 --image-size 256 --out .gpu/stack256)
set -u; export PYTHONUNBUFFERED=1 PYTHONPATH=$PWD/src
nvidia-smi --query-gpu=name --format=csv,noheader | tee $OUT/precision.txt
for p in fp32 bf16; do for e in 2 6; do
  python3 -m clothlab.cli.main lsr train .gpu/stack256 --beta 2 --gamma 100 --device cuda --threads 8 \
    --quiet --precision $p --epochs $e --out /tmp/p_${p}_$e > /tmp/p_${p}_$e.log 2>&1 || tail -5 /tmp/p_${p}_$e.log
  python3 - $p $e <<'PY' | tee -a $OUT/precision.txt
import json, sys
p, e = sys.argv[1], sys.argv[2]
d = json.load(open(f"/tmp/p_{p}_{e}/model.json"))
h = d["history"][-1]
print(p, e, "seconds %.2f" % d["seconds"], "last epoch: recon %.2f kl %.2f action %.4f dm %.2f" % (h["recon"], h["kl"], h["action"], h["dm"]))
PY
done; done
