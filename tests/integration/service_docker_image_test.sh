#!/usr/bin/env bash
# What can be checked of docker/ without a Docker engine (docs/deployment.md): the static
# checks of check_docker_files.py (stages, non-root, volume, compose replicas and nginx); every
# runtime package exists in Debian bookworm; every shared library the built acsmesh-server and
# acsmesh need (readelf NEEDED) belongs to a runtime package; the image's HEALTHCHECK command
# passes against a real server and fails against none; the compose nginx renders and passes
# nginx -t.
# Usage: service_docker_image_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
root=$(cd "$(dirname "$0")/../.." && pwd)
if ! "$py" -c "import yaml" 2>/dev/null; then
  echo "SKIP: python3-yaml is needed (scripts/setup.sh installs it)"
  exit 0
fi
"$py" "$(dirname "$0")/check_docker_files.py" "$root" >"$tmp/static.txt"
check "static checks of the Dockerfiles and compose" test $? -eq 0
cat "$tmp/static.txt"
read -r -a runtime <<<"$(sed -n 's/^runtime-packages: //p' "$tmp/static.txt")"
read -r -a health <<<"$(sed -n 's/^healthcheck: //p' "$tmp/static.txt")"

if apt-cache show --no-all-versions libc6 >/dev/null 2>&1; then
  apt-cache show --no-all-versions "${runtime[@]}" 2>/dev/null | sed -n 's/^Package: //p' \
    >"$tmp/archive.txt"
  missing=()
  for p in "${runtime[@]}"; do grep -qx "$p" "$tmp/archive.txt" || missing+=("$p"); done
  [ ${#missing[@]} -eq 0 ] || echo "not in the archive: ${missing[*]}"
  check "all ${#runtime[@]} runtime packages are in Debian's archive" test ${#missing[@]} -eq 0
else
  echo "SKIP (archive): apt lists are empty; run apt-get update to check package names"
fi

# Each NEEDED library, resolved as the loader does, must belong to a runtime package (dpkg
# knows merged-/usr files under either path, so both are asked).
unowned=()
for exe in "$server_bin" "$bin"; do
  ldd "$exe" >"$tmp/ldd.txt"
  for lib in $(readelf -d "$exe" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    path=$(awk -v l="$lib" '$1 == l { print $3 }' "$tmp/ldd.txt")
    owner=$(dpkg -S "$path" "$(readlink -f "$path")" 2>/dev/null | head -1 | cut -d: -f1)
    [[ " ${runtime[*]} " == *" $owner "* ]] || unowned+=("$(basename "$exe"):$lib(${owner:-none})")
  done
done
[ ${#unowned[@]} -eq 0 ] || echo "libraries outside the runtime stage: ${unowned[*]}"
check "every library the binaries need comes from a runtime package" test ${#unowned[@]} -eq 0

# The HEALTHCHECK command, pointed at a real server instead of the container's port; the server
# runs with the image's malloc tunable.
tunables=$(sed -n 's/^glibc-tunables: //p' "$tmp/static.txt")
GLIBC_TUNABLES=$tunables start_server
tr '\0' '\n' <"/proc/$server_pid/environ" | grep -qx "GLIBC_TUNABLES=$tunables"
check "the server runs with the image's GLIBC_TUNABLES ($tunables)" test $? -eq 0
cmd=("${health[@]}")
for k in "${!cmd[@]}"; do [[ ${cmd[$k]} == 127.0.0.1:* ]] && cmd[$k]=$addr; done
cmd[0]=$bin
"${cmd[@]}" >/dev/null
check "the HEALTHCHECK command passes on a serving server" test $? -eq 0
kill -TERM "$server_pid"; wait "$server_pid" 2>/dev/null
"${cmd[@]}" >/dev/null 2>&1
check "the HEALTHCHECK command fails when the server is gone" test $? -ne 0

# The compose proxy's configuration as its entrypoint renders it (backends by service name).
nginx_bin=$(command -v nginx || echo /usr/sbin/nginx)
if [ -x "$nginx_bin" ]; then
  mkdir -p "$tmp/ngx"
  sh "$root/docker/nginx/render-conf.sh" "$root/docker/nginx/acsmesh.conf.template" 0.0.0.0:8080 \
    localhost:50051 localhost:50052 >"$tmp/ngx/acsmesh.conf"
  sed "s#/etc/nginx/acsmesh/acsmesh.conf#$tmp/ngx/acsmesh.conf#; s#/tmp/nginx#$tmp/ngx/#" \
    "$root/docker/nginx/nginx.conf" >"$tmp/ngx/nginx.conf"
  "$nginx_bin" -t -q -p "$tmp/ngx" -c "$tmp/ngx/nginx.conf" 2>"$tmp/ngx/t.err"
  check "the compose nginx configuration passes nginx -t" test $? -eq 0
  cat "$tmp/ngx/t.err"
  sh "$root/docker/nginx/render-conf.sh" "$root/docker/nginx/acsmesh.conf.template" 0.0.0.0:1 \
    'evil;host' >/dev/null 2>&1
  check "render-conf.sh refuses a malformed backend" test $? -ne 0
else
  echo "SKIP (nginx -t): nginx is needed (scripts/setup.sh installs nginx-light)"
fi
finish
