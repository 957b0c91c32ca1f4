# Throw-away Slurm clusters for tests, sourced by tests/cluster/slurm*_test.sh: munged,
# slurmctld and slurmd run as children of the test with every file in $SLURM_TMP, on free
# ports, and are stopped by slurm_cluster_stop (call it from an EXIT trap). One node on this
# machine's loopback, or several nodes in network namespaces (tests/cluster/netns_hosts.sh).
#
#   slurm_cluster_start DIR                  # DIR: a fresh directory (shared "storage" too)
#   slurm_netns_cluster_start DIR n1 n2 n3   # slurmctld in netns host ctl, slurmd in n1..n3
#   "${SLURM_CLIENT[@]}" sbatch ...          # SLURM_CONF in the environment names the cluster
#   slurm_cluster_stop

# Prints the reason and exits 77 (ctest's SKIP_RETURN_CODE) when this machine cannot run Slurm.
slurm_cluster_can_run() {
  local missing=()
  for tool in munged slurmctld slurmd sbatch srun scontrol sinfo; do
    command -v "$tool" > /dev/null || missing+=("$tool")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "SKIP: Slurm is not installed (missing: ${missing[*]}); deploy/install-deps.sh installs slurmctld slurmd slurm-client munge"
    exit 77
  fi
  if [ "$(id -u)" -ne 0 ]; then
    echo "SKIP: the Slurm test starts slurmd, which must run as root (this is uid $(id -u))"
    exit 77
  fi
}

# A TCP port nobody listens on now (the kernel picks it).
free_port() {
  "${PYTHON:-python3}" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

slurm_cluster_start() {
  slurm_files_and_munge "$1" || return 1
  # This machine as the one node: slurmd -C reports its CPUs, sockets and memory.
  SLURM_NODE=$(hostname -s)
  SLURM_NODES=("$SLURM_NODE")
  local node_line
  node_line=$(slurmd -C | head -1)
  mkdir -p "$SLURM_TMP/spool/$SLURM_NODE"
  slurm_write_conf "$SLURM_NODE(127.0.0.1)" "$node_line NodeAddr=127.0.0.1 State=UNKNOWN" "$SLURM_NODE"
  slurmctld -D -c -f "$SLURM_CONF" > "$SLURM_TMP/log/slurmctld.out" 2>&1 &
  SLURMCTLD_PID=$!
  slurmd -D -f "$SLURM_CONF" -N "$SLURM_NODE" > "$SLURM_TMP/log/slurmd.out" 2>&1 &
  SLURMD_PIDS=($!)
  slurm_await_idle || return 1
  echo "slurm: node $SLURM_NODE idle ($node_line)"
}

# A multi-node cluster: slurmctld in the netns host "ctl", one slurmd per netns host named in
# $@ (tests/cluster/netns_hosts.sh, already up), each with its own node name and address, all
# sharing one munged (its socket is a file, which every namespace sees). Every node declares
# this machine's CPUs and memory, as slurmd -C finds them in each namespace. Slurm clients
# must then run in the ctl namespace: prefix them with "${SLURM_CLIENT[@]}".
slurm_netns_cluster_start() {
  local dir=$1
  shift
  slurm_files_and_munge "$dir" || return 1
  SLURM_NODES=("$@")
  local hw node nodes_conf=""
  hw=$(slurmd -C | head -1 | sed 's/^NodeName=[^ ]* //')
  for node in "${SLURM_NODES[@]}"; do
    nodes_conf+="NodeName=$node NodeAddr=${NETNS_ADDR[$node]} $hw State=UNKNOWN"$'\n'
  done
  local nodelist
  nodelist=$(IFS=,; echo "${SLURM_NODES[*]}")
  # slurmctld checks that it runs on SlurmctldHost: the machine's name, at ctl's address.
  slurm_write_conf "$(hostname -s)(${NETNS_ADDR[ctl]})" "$nodes_conf" "$nodelist"
  SLURM_CLIENT=(nsenter --net="/run/netns/$(netns_name ctl)")  # a command: timeout runs it too
  netns_enter ctl slurmctld -D -c -f "$SLURM_CONF" \
    > "$SLURM_TMP/log/slurmctld.out" 2>&1 &
  SLURMCTLD_PID=$!
  SLURMD_PIDS=()
  for node in "${SLURM_NODES[@]}"; do
    mkdir -p "$SLURM_TMP/spool/$node"
    netns_enter "$node" slurmd -D -f "$SLURM_CONF" -N "$node" \
      > "$SLURM_TMP/log/slurmd-$node.out" 2>&1 &
    SLURMD_PIDS+=($!)
  done
  slurm_await_idle || return 1
  echo "slurm: nodes ${SLURM_NODES[*]} idle, each in its own namespace ($hw)"
}

# The cluster's files in $1, a fresh munge key and a munged on a private socket (the host's
# munge, if any, is untouched); exports SLURM_CONF and starts the reaper.
slurm_files_and_munge() {
  SLURM_TMP=$1
  SLURM_CLIENT=()
  mkdir -p "$SLURM_TMP"/{state,spool,log}
  chmod 755 "$SLURM_TMP"
  mkdir -p "$SLURM_TMP/munge"
  chmod 755 "$SLURM_TMP/munge"  # clients of every user must reach the socket
  dd if=/dev/urandom of="$SLURM_TMP/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$SLURM_TMP/munge/munge.key"
  MUNGE_SOCKET=$SLURM_TMP/munge/munge.socket
  # Every process of this cluster (daemons, slurmstepd, job tasks) inherits this path; that is
  # how slurm_kill_leftovers finds them, even those that run in sessions of their own.
  export SLURM_CONF=$SLURM_TMP/slurm.conf
  slurm_start_reaper
  munged --force --foreground --key-file="$SLURM_TMP/munge/munge.key" --socket="$MUNGE_SOCKET" \
    --pid-file="$SLURM_TMP/munge/munged.pid" --log-file="$SLURM_TMP/log/munged.log" \
    --seed-file="$SLURM_TMP/munge/munged.seed" 2> "$SLURM_TMP/log/munged.err" &
  MUNGED_PID=$!
  for _ in $(seq 50); do [ -S "$MUNGE_SOCKET" ] && break; sleep 0.1; done
  [ -S "$MUNGE_SOCKET" ] || { echo "FAIL: munged did not start"; cat "$SLURM_TMP/log/munged.log"; return 1; }
}

# slurm.conf: $1 SlurmctldHost, $2 the node lines, $3 the partition's nodes. Per-node paths
# use %n (the node name), so several slurmd share one machine.
slurm_write_conf() {
  cat > "$SLURM_CONF" <<CONF
ClusterName=dronerltest
SlurmctldHost=$1
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
StateSaveLocation=$SLURM_TMP/state
SlurmdSpoolDir=$SLURM_TMP/spool/%n
SlurmctldPidFile=$SLURM_TMP/slurmctld.pid
SlurmdPidFile=$SLURM_TMP/slurmd-%n.pid
SlurmctldLogFile=$SLURM_TMP/log/slurmctld.log
SlurmdLogFile=$SLURM_TMP/log/slurmd-%n.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MailProg=/bin/true
PlugStackConfig=$SLURM_TMP/plugstack.conf
KillWait=5
MinJobAge=600
$2
PartitionName=test Nodes=$3 Default=YES MaxTime=10 State=UP OverSubscribe=NO
CONF
  : > "$SLURM_TMP/plugstack.conf"
}

# Waits (30 s at most) until every node of SLURM_NODES is idle.
slurm_await_idle() {
  local states="" want
  want=$(printf 'idle\n%.0s' "${SLURM_NODES[@]}")
  for _ in $(seq 150); do
    states=$("${SLURM_CLIENT[@]}" sinfo -h -N -o %T 2> /dev/null || true)
    [ "$states" = "$want" ] && return 0
    sleep 0.2
  done
  echo "FAIL: the Slurm nodes did not all become idle (states: ${states//$'\n'/ })"
  tail -n 20 "$SLURM_TMP"/log/*.log "$SLURM_TMP"/log/*.out
  return 1
}

# Cancels a job and waits (10 s at most) until it has left the node, so its learner can stop
# cleanly; slurm_cluster_stop kills whatever is left. A no-op once slurmctld is gone.
slurm_cancel_and_wait() {
  local job=$1 state deadline=$((SECONDS + 10))
  kill -0 "${SLURMCTLD_PID:-0}" 2> /dev/null || return 0
  timeout 5 "${SLURM_CLIENT[@]}" scancel "$job" 2> /dev/null || true
  while [ $SECONDS -lt $deadline ]; do
    state=$(timeout 2 "${SLURM_CLIENT[@]}" scontrol show job "$job" -o 2> /dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p') || true
    case "$state" in RUNNING | COMPLETING | PENDING | CONFIGURING) sleep 0.1 ;; *) break ;; esac
  done
}

# Stops the daemons this test started (by pid), waiting for each, then kills whatever of this
# cluster is left: slurmstepd and job tasks run in their own sessions (a signal to the test's
# process group misses them), but every one of them carries this cluster's SLURM_CONF path in
# its environment, and no other process does. Safe to call twice.
slurm_cluster_stop() {
  local pid
  for pid in ${SLURMD_PIDS[@]+"${SLURMD_PIDS[@]}"} ${SLURMCTLD_PID:-} ${MUNGED_PID:-}; do
    kill -TERM "$pid" 2>/dev/null || continue
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  SLURMD_PIDS=() SLURMCTLD_PID="" MUNGED_PID=""
  [ -n "${SLURM_CONF:-}" ] && slurm_kill_leftovers "$SLURM_CONF" $$
  return 0
}

# Kills every process whose environment holds SLURM_CONF=$1, except pid $2 (the caller). One
# grep reads every environment (NUL-separated entries, -z), which stays quick on a busy machine.
slurm_kill_leftovers() {
  local environ pid
  for environ in $(grep -lzxF "SLURM_CONF=$1" /proc/[0-9]*/environ 2> /dev/null); do
    pid=${environ#/proc/}
    pid=${pid%/environ}
    [ "$pid" = "$2" ] && continue
    kill -KILL "$pid" 2> /dev/null || true
  done
}

# If the test itself is killed (SIGKILL from a time-out), a detached watcher without SLURM_CONF
# in its own environment still kills the cluster and removes its files (SLURM_TMP, or the
# directory SLURM_REAPER_REMOVES names) and the network namespaces SLURM_REAPER_NETNS names.
slurm_start_reaper() {
  local test_pid=$$ conf=$SLURM_CONF dir=${SLURM_REAPER_REMOVES:-$SLURM_TMP}
  env -u SLURM_CONF setsid bash -c "$(declare -f slurm_kill_leftovers)
    while kill -0 $test_pid 2> /dev/null; do sleep 0.5; done
    slurm_kill_leftovers '$conf' \$\$
    for ns in ${SLURM_REAPER_NETNS:-}; do ip netns del \$ns 2> /dev/null; done
    rm -rf '$dir'" > /dev/null 2>&1 < /dev/null &
}
