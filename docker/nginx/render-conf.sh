#!/bin/sh
# Renders acsmesh.conf.template: render-conf.sh TEMPLATE LISTEN BACKEND... > acsmesh.conf
# BACKEND is HOST:PORT (one acsmesh-server replica each). POSIX sh: runs in the nginx image
# (docker-entrypoint) and in the loopback test alike.
set -eu
template=$1
listen=$2
shift 2
[ $# -ge 1 ] || { echo "render-conf.sh: give at least one backend HOST:PORT" >&2; exit 2; }
servers=""
for b in "$@"; do
  case $b in
    *[!A-Za-z0-9.:_-]* | "") echo "render-conf.sh: bad backend '$b'" >&2; exit 2 ;;
  esac
  # max_fails/fail_timeout: after one failed connect the replica is skipped for 10 s, and its
  # sessions move to the next replica on the ring (which loads them from the state directory).
  servers="$servers    server $b max_fails=1 fail_timeout=10s;
"
done
awk -v listen="$listen" -v servers="$servers" '
  /^@UPSTREAM_SERVERS@$/ { printf "%s", servers; next }
  { gsub(/@LISTEN@/, listen); print }
' "$template"
