# The harness on the GPU machine (see prepare.sh): assembles warp, installs warp+newton to $HOME/site.
set -x
cp .gpu/w3/* .gpu/rest/* $HOME/wp/ && cd $HOME/wp && cat warp.part.* > warp_lang-1.19.0-py3-none-manylinux_2_28_x86_64.whl && rm warp.part.* && python3 -m pip install -q --no-index --no-deps --no-compile --target $HOME/site $HOME/wp/*.whl && cd - || exit 1
P=$(python3 -c "import sysconfig;print(sysconfig.get_paths()['purelib'])"); cp -r .gpu/erd/share $P/
export PYTHONPATH=$HOME/site:$PWD/src:$PWD/benchmarks PYTHONUNBUFFERED=1
nvidia-smi --query-gpu=name,memory.total --format=csv
timeout 420 python3 benchmarks/harness.py --device cuda --scenarios towel,towel-panda,tshirt-head,towel-batch,towel-panda-batch --presets coarse,default --seconds 3 --out $OUT/harness-cuda.json 2>&1 | grep -v "^Warp" | tail -40
