# Shared by the service_*_test.sh scripts, after harness.bash: start_server [FLAGS...] starts
# the real acsmesh-server (next to the acsmesh binary) on a free loopback port and sets
# server_pid and addr; the EXIT trap always stops every server started and removes tmp.
# The server's stderr (its call log) goes to $server_log if set, else to $tmp/server.log.
server_bin=$(dirname "$bin")/acsmesh-server
server_pids=()
stop_servers() {
  for p in "${server_pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${server_pids[@]}"; do wait "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
trap stop_servers EXIT
start_server() {
  local port_file
  port_file=$(mktemp -u "$tmp/port.XXXXXX")
  "$server_bin" --listen 127.0.0.1:0 --port-file "$port_file" --drain-delay 0 --grace-period 5 \
    --engine-threads 1 "$@" 2>>"${server_log:-$tmp/server.log}" &
  server_pid=$!
  server_pids+=("$server_pid")
  for _ in $(seq 300); do
    [ -s "$port_file" ] && break
    kill -0 "$server_pid" 2>/dev/null || break
    sleep 0.1
  done
  if [ ! -s "$port_file" ]; then
    echo "FAIL: acsmesh-server did not start"; cat "${server_log:-$tmp/server.log}"; exit 1
  fi
  addr=127.0.0.1:$(cat "$port_file")
}
# json FILE EXPR: evaluates a Python expression on the JSON object j read from FILE.
json() { "$py" -c "import json,sys; j=json.load(open(sys.argv[1])); print($2)" "$1"; }
