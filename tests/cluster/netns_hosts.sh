# "Hosts" on one machine for tests, sourced by tests/cluster/multihost_test.sh and
# slurm_multinode_test.sh: a network namespace per host, each with one veth link into a switch
# namespace holding a bridge. Addresses come from 198.18.0.0/15 (RFC 2544's benchmarking range)
# and live only inside these namespaces: the machine's own namespace gets no address and no route.
# The hosts are the learner and two workers unless the caller sets NETNS_HOSTS (names) and
# NETNS_ADDR (name -> address in 198.18.77.0/24) before sourcing this file.
#
#   netns_hosts_can_run        # exits 77 with the reason where namespaces cannot be made
#   netns_hosts_up             # creates ${NETNS_PREFIX}sw and ${NETNS_PREFIX}HOST for each host
#   netns_run learner CMD...   # runs CMD inside a host's namespace
#   netns_enter n1 CMD...      # the same, but only the network changes (see below)
#   netns_link_down w1 / netns_link_up w1   # cuts / restores a host's only link
#   netns_hosts_down           # deletes everything created (safe to call twice)

NETNS_PREFIX=${NETNS_PREFIX:-drl$$}
if [ -z "${NETNS_HOSTS+set}" ]; then
  NETNS_HOSTS=(learner w1 w2)
  declare -A NETNS_ADDR=([learner]=198.18.77.1 [w1]=198.18.77.2 [w2]=198.18.77.3)
fi

netns_hosts_can_run() {
  if ! command -v ip > /dev/null; then
    echo "SKIP: iproute2 (ip) is not installed; deploy/install-deps.sh installs it"
    exit 77
  fi
  if [ "$(id -u)" -ne 0 ]; then
    echo "SKIP: creating network namespaces needs root (this is uid $(id -u))"
    exit 77
  fi
  local probe=${NETNS_PREFIX}probe
  if ! ip netns add "$probe" 2> /dev/null; then
    echo "SKIP: this machine cannot create network namespaces (ip netns add failed)"
    exit 77
  fi
  if ! ip -n "$probe" link add "${probe}a" type veth peer name "${probe}b" 2> /dev/null ||
    ! ip -n "$probe" link add "${probe}br" type bridge 2> /dev/null; then
    ip netns del "$probe"
    echo "SKIP: this machine cannot create veth pairs or bridges inside a namespace"
    exit 77
  fi
  ip netns del "$probe"
}

netns_name() { echo "${NETNS_PREFIX}$1"; }
netns_run() {
  local host=$1
  shift
  ip netns exec "$(netns_name "$host")" "$@"
}

# `ip netns exec` also mounts a fresh /sys for the namespace, which hides /sys/fs/cgroup;
# daemons that need cgroups (slurmd) enter only the network namespace. Both exec CMD, so $!
# of a backgrounded call is CMD's own pid.
netns_enter() {
  local host=$1
  shift
  nsenter --net="/run/netns/$(netns_name "$host")" "$@"
}

netns_hosts_up() {
  local sw
  sw=$(netns_name sw)
  ip netns add "$sw"
  ip -n "$sw" link add br0 type bridge
  ip -n "$sw" link set br0 up
  ip -n "$sw" link set lo up
  local host ns
  for host in "${NETNS_HOSTS[@]}"; do
    ns=$(netns_name "$host")
    ip netns add "$ns"
    ip -n "$ns" link set lo up
    # eth0 inside the host, port-HOST on the switch.
    ip -n "$sw" link add "port-$host" type veth peer name eth0 netns "$ns"
    ip -n "$sw" link set "port-$host" master br0 up
    ip -n "$ns" addr add "${NETNS_ADDR[$host]}/24" dev eth0
    ip -n "$ns" link set eth0 up
  done
  # Bridge ports may take a moment before they carry traffic: wait until every host reaches
  # the first one.
  local first=${NETNS_HOSTS[0]} all
  for _ in $(seq 50); do
    all=1
    for host in "${NETNS_HOSTS[@]:1}"; do netns_reachable "$host" "$first" || { all=0; break; }; done
    [ "$all" = 1 ] && return 0
    sleep 0.2
  done
  echo "FAIL: the namespaces cannot reach each other"
  return 1
}

# True when host $1 reaches host $2 over TCP within 1 s (a refused connection counts: the
# peer's kernel answered). No ping needed.
netns_reachable() {
  netns_run "$1" "${PYTHON:-python3}" -c '
import socket, sys
try:
    socket.create_connection((sys.argv[1], 9), timeout=1).close()
except ConnectionRefusedError:
    pass
except OSError:
    sys.exit(1)' "${NETNS_ADDR[$2]}"
}

# Cuts a host's only link on the switch side, as if its cable were pulled.
netns_link_down() { ip -n "$(netns_name sw)" link set "port-$1" down; }
netns_link_up() { ip -n "$(netns_name sw)" link set "port-$1" up; }

netns_hosts_down() {
  local host
  for host in sw "${NETNS_HOSTS[@]}"; do
    ip netns pids "$(netns_name "$host")" 2> /dev/null | xargs -r kill -KILL 2> /dev/null || true
    ip netns del "$(netns_name "$host")" 2> /dev/null || true
  done
}
