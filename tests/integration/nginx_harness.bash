# Shared by service_nginx_*_test.sh and bench/service/nginx_scaleout_bench.sh, after harness.bash
# and service_harness.bash: N real acsmesh-server replicas behind a real nginx from Debian on
# loopback, configured from docker/nginx/acsmesh.conf.template (the file compose ships).
#   start_backend I [FLAGS...]  replica I (1..N), log $tmp/backend-I.log, sets backend_addr[I]
#   stop_backend I              SIGTERM replica I and wait for it (drain, then exit)
#   start_nginx I...            nginx in the foreground on a free port in front of replicas I...,
#                               sets proxy (HOST:PORT); error log $tmp/nginx/error.log
#   backend_of SESSION          the replica whose log holds the session's calls ("" if none,
#                               "I J" if several)
#   calls_on I SESSION          how many calls of SESSION replica I logged
#   skip_without_nginx          for tests: SKIP (exit 0) with a reason when nginx is missing
# backend_flags (array) is passed to every replica (e.g. a shared --state-dir).
nginx_bin=$(command -v nginx || echo /usr/sbin/nginx)
skip_without_nginx() {
  if [ ! -x "$nginx_bin" ]; then
    echo "SKIP: nginx is needed (scripts/setup.sh installs Debian's nginx-light)"
    exit 0
  fi
}
nginx_template=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/docker/nginx
declare -a backend_addr backend_pid
backend_flags=()
nginx_pid=
stop_nginx() {
  if [ -n "$nginx_pid" ]; then
    kill -QUIT "$nginx_pid" 2>/dev/null
    wait "$nginx_pid" 2>/dev/null
    nginx_pid=
  fi
}
trap 'stop_nginx; stop_servers' EXIT
start_backend() {
  local i=$1
  shift
  server_log=$tmp/backend-$i.log start_server --log-level info "${backend_flags[@]}" "$@"
  backend_addr[$i]=$addr
  backend_pid[$i]=$server_pid
}
stop_backend() {
  kill -TERM "${backend_pid[$1]}" 2>/dev/null
  wait "${backend_pid[$1]}" 2>/dev/null
}
free_port() {
  "$py" -c "import socket; s=socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])"
}
start_nginx() {
  local dir=$tmp/nginx port servers=() i
  mkdir -p "$dir/temp"
  for i in "$@"; do servers+=("${backend_addr[$i]}"); done
  port=$(free_port)
  sh "$nginx_template/render-conf.sh" "$nginx_template/acsmesh.conf.template" "127.0.0.1:$port" \
    "${servers[@]}" >"$dir/acsmesh.conf" || return 1
  # The main file only places pid, logs and temp files in the test's folder; the acsmesh part
  # is the rendered template, as in the compose proxy.
  cat >"$dir/nginx.conf" <<NGINX
worker_processes 1;
pid $dir/nginx.pid;
error_log $dir/error.log info;
events { worker_connections 512; }
http {
    access_log $dir/access.log;
    client_body_temp_path $dir/temp/body;
    proxy_temp_path $dir/temp/proxy;
    fastcgi_temp_path $dir/temp/fastcgi;
    uwsgi_temp_path $dir/temp/uwsgi;
    scgi_temp_path $dir/temp/scgi;
    include $dir/acsmesh.conf;
}
NGINX
  # As root nginx's workers run as nobody: they must reach the temp folder.
  if [ "$(id -u)" -eq 0 ]; then chmod 755 "$tmp" "$dir" && chmod 777 "$dir/temp"; fi
  "$nginx_bin" -t -q -p "$dir" -c "$dir/nginx.conf" -g 'daemon off;' || return 1
  "$nginx_bin" -p "$dir" -c "$dir/nginx.conf" -g 'daemon off;' 2>>"$dir/error.log" &
  nginx_pid=$!
  proxy=127.0.0.1:$port
  for _ in $(seq 100); do
    "$bin" health --server "$proxy" --deadline 2 >/dev/null 2>&1 && return 0
    kill -0 "$nginx_pid" 2>/dev/null || break
    sleep 0.1
  done
  echo "FAIL: nginx did not come up"; cat "$dir/error.log"; return 1
}
calls_on() { grep -c "call method=[A-Za-z]* session=$2 " "$tmp/backend-$1.log"; }
backend_of() {
  local i out=()
  for i in "${!backend_addr[@]}"; do
    [ "$(calls_on "$i" "$1")" -gt 0 ] && out+=("$i")
  done
  echo "${out[*]}"
}
