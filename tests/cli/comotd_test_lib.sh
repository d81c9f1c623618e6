# shellcheck shell=bash
# Starting and stopping a real comotd for the CLI tests; sourced after cli_test_lib.sh, with
# $comotd the path of the server binary.

stop() {  # stop PID: SIGTERM and wait
  [[ -n $1 ]] && kill -TERM "$1" 2>/dev/null && wait "$1" 2>/dev/null
}
port_in_use() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
free_port() {
  local port
  while :; do
    port=$((20000 + RANDOM % 30000))
    port_in_use "$port" || { echo "$port"; return; }
  done
}

start_comotd() {  # start_comotd LOG ARGS...: sets pid and grpc_port, or exits with the log
  local log=$1
  shift
  # A port may be taken between the check and comotd's bind; comotd then exits, and we try again.
  for _ in 1 2 3 4 5; do
    grpc_port=$(free_port)
    http_port=$(free_port)
    "$comotd" --grpc-listen "127.0.0.1:$grpc_port" --http-listen "127.0.0.1:$http_port" "$@" >"$log" 2>&1 &
    pid=$!
    for _ in $(seq 1 150); do
      kill -0 "$pid" 2>/dev/null || break
      port_in_use "$grpc_port" && return
      sleep 0.2
    done
    stop "$pid"
    pid=
  done
  echo "FAIL comotd did not start; its log:"
  cat "$log"
  exit 1
}

