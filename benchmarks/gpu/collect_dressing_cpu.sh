#!/usr/bin/env bash
# Waits WAIT seconds (default 300), then copies the runs of run_dressing_cpu.sh (/tmp/runs) to
# $OUT as one archive, runs.tgz (a call returns a limited number of files), without videos and
# recordings: run.json, finished trials' results and pictures, sheets. Keep WAIT some 30 s under
# the call's time limit, or the call is stopped before it packs.
set -u
L=$OUT/log.txt; t0=$(date +%s)
log() { echo "[$(( $(date +%s) - t0 )) s] $*" | tee -a $L; }
end=$(( t0 + ${WAIT:-300} ))
while [ $(date +%s) -lt $end ]; do
  sleep 20
  pgrep -f "protocol run dressing" >/dev/null || break
done
log "$(pgrep -fc 'clothlab.cli.main protocol run') run processes; load $(cut -d' ' -f1-3 /proc/loadavg)"
for f in /tmp/runs/*.log; do log "$(basename $f): $(grep -v '^Warp' $f | tail -2 | tr '\n' ' ')"; done
log "$(ps -eo comm | grep -c python) python processes"
(cd /tmp/runs && find . \( -name "*.json" -o -name "*.md" -o -name "*.csv" -o -name "*.xlsx" \
  -o -name "*.log" -o -name "*.png" \) -size -2048k | tar -czf $OUT/runs.tgz -T -)
log "packed $(tar -tzf $OUT/runs.tgz | grep -c result.json) finished trials"
