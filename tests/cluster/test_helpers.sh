# Small helpers shared by the tests/cluster shell tests.

fail() {
  echo "FAIL: $*"
  exit 1
}

# Debian's python3 has python3-zmq and python3-yaml (deploy/install-deps.sh); prefer it over a
# python3 earlier on PATH that may lack them.
PYTHON=python3
[ -x /usr/bin/python3 ] && PYTHON=/usr/bin/python3

# Prints the status JSON of the learner whose run directory (or status endpoint) is $1.
probe_status() { "$PYTHON" "$(dirname "${BASH_SOURCE[0]}")/status_probe.py" "$1" "${2:-1000}"; }

# True when the Python expression $2 holds for the JSON text $1 (bound to d).
python3_json() { "$PYTHON" -c "import json,sys; d=json.loads(sys.argv[1]); sys.exit(0 if ($2) else 1)" "$1"; }

# Field $2 of the JSON file $1.
json_field() { "$PYTHON" -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }

wait_for_file() {  # path, seconds
  for _ in $(seq $(($2 * 10))); do
    [ -s "$1" ] && return 0
    sleep 0.1
  done
  return 1
}

# Stops processes by pid: TERM, a moment, then KILL; waits for each.
stop_pids() {
  local pid
  for pid in "$@"; do kill -TERM "$pid" 2> /dev/null || true; done
  for pid in "$@"; do
    for _ in $(seq 30); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2> /dev/null || true
    wait "$pid" 2> /dev/null || true
  done
}

# Field $2 of the JSON text $1.
python3_json_field() { "$PYTHON" -c "import json,sys; print(json.loads(sys.argv[1])[sys.argv[2]])" "$1" "$2"; }
