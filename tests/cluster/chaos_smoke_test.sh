#!/usr/bin/env bash
# ClusterChaosSmokeTest: a 15-second `dronerl bench chaos` on the smoke config with three fault
# kinds, worker kill -9, garbage peers and cut links (a worker behind a veth link that is
# severed for longer than the heartbeat time-out). Every checkpoint loads, every periodic
# evaluation finishes, throughput comes back, and each cut link made its worker rejoin. Where
# namespaces cannot be made (not root, no iproute2) the bench says why and the test checks
# the other faults.
#   tests/cluster/chaos_smoke_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
SOURCE_DIR=$(cd "$1" && pwd)
BIN_DIR=$(cd "$2" && pwd)
HERE=$(cd "$(dirname "$0")" && pwd)
source "$HERE/test_helpers.sh"

out=$("$BIN_DIR/dronerl" bench chaos --config "$SOURCE_DIR/configs/smoke.yaml" --envs 4 \
  --faults worker_kill9,garbage_peer,cut_link --minutes 0.25 --warmup-s 3 --recovery-s 5 \
  --seed 7 --json) || fail "the chaos bench failed: $out"
json=$(echo "$out" | tail -n 1)
echo "$json"
python3_json "$json" 'd["faults_injected"] >= 3' || fail "fewer than 3 faults injected"
python3_json "$json" 'd["checkpoints_checked"] > 0 and d["checkpoints_loadable_pct"] == 100' ||
  fail "a checkpoint does not load"
python3_json "$json" 'd["eval_jobs_completed"] > 0 and d["eval_jobs_completed_pct"] == 100' ||
  fail "a periodic evaluation did not finish"
python3_json "$json" 'd["throughput_recovered_pct"] >= 50' || fail "throughput did not come back"
if python3_json "$json" 'd["cut_link_unavailable"] == ""'; then
  python3_json "$json" 'd["faults"]["cut_link"] >= 1 and d["linked_worker_reconnects"] >= 1' ||
    fail "no cut link made its worker reconnect"
  echo "PASS: $(python3_json "$json" 'print(d["faults"]) or True' | tail -n 1)"
else
  echo "PASS without cut links: $(python3_json "$json" 'print(d["cut_link_unavailable"]) or True')"
fi
