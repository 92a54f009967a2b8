#!/bin/sh
# Renders the acsmesh upstream from ACSMESH_BACKENDS ("host:port host:port ...") and
# ACSMESH_PROXY_LISTEN, then runs nginx in the foreground.
set -eu
# shellcheck disable=SC2086
/etc/nginx/acsmesh/render-conf.sh /etc/nginx/acsmesh/acsmesh.conf.template \
  "${ACSMESH_PROXY_LISTEN:-0.0.0.0:8080}" ${ACSMESH_BACKENDS:?set ACSMESH_BACKENDS} \
  > /etc/nginx/acsmesh/acsmesh.conf
exec nginx -c /etc/nginx/acsmesh/nginx.conf -g 'daemon off;'
