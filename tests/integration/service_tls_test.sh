#!/usr/bin/env bash
# TLS and mTLS of the real acsmesh-server on loopback with certificates made here by openssl:
# a TLS client that trusts the CA gets through; plaintext and untrusted clients do not; with
# --client-ca only clients holding a certificate signed by that CA are served.
# Usage: service_tls_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
source "$(dirname "$0")/service_harness.bash"
if ! command -v openssl >/dev/null; then
  echo "SKIP: openssl is needed to make test certificates (scripts/setup.sh installs it)"
  exit 0
fi
cd "$tmp"
make_cert() {  # NAME SIGNER: key + certificate for 127.0.0.1 signed by SIGNER (a CA name)
  openssl req -newkey rsa:2048 -nodes -keyout "$1.key" -subj "/CN=$1" -out "$1.csr" 2>/dev/null
  printf 'subjectAltName=IP:127.0.0.1,DNS:localhost\n' >"$1.ext"
  openssl x509 -req -in "$1.csr" -CA "$2.crt" -CAkey "$2.key" -CAcreateserial -days 2 \
    -extfile "$1.ext" -out "$1.crt" 2>/dev/null
}
for ca in ca other_ca; do
  openssl req -x509 -newkey rsa:2048 -nodes -keyout $ca.key -subj "/CN=$ca" -days 2 \
    -out $ca.crt 2>/dev/null
done
make_cert server ca
make_cert client ca
make_cert stranger other_ca
cd - >/dev/null

start_server --tls-cert "$tmp/server.crt" --tls-key "$tmp/server.key"
"$bin" session create --server "$addr" --tls-ca "$tmp/ca.crt" --id-only >"$tmp/s.txt" 2>"$tmp/e.txt"
check "TLS: a client trusting the CA is served" test -s "$tmp/s.txt"
"$bin" session create --server "$addr" --id-only >/dev/null 2>&1
check "TLS: a plaintext client is refused" test $? -ne 0
"$bin" session create --server "$addr" --tls-ca "$tmp/other_ca.crt" --id-only >/dev/null 2>&1
check "TLS: a client trusting another CA is refused" test $? -ne 0
"$bin" remesh "$data/cylinder.obj" -o "$tmp/r.obj" --server "$addr" --quiet 2>/dev/null
check "TLS: plaintext remesh --server is refused" test $? -ne 0
"$bin" remesh "$data/cylinder.obj" -o "$tmp/r.obj" --server "$addr" --tls-ca "$tmp/ca.crt" \
  --quiet 2>"$tmp/e_remesh.txt"
check "TLS: remesh --server --tls-ca writes the result" test -s "$tmp/r.obj"

start_server --tls-cert "$tmp/server.crt" --tls-key "$tmp/server.key" --client-ca "$tmp/ca.crt"
tls=(--server "$addr" --tls-ca "$tmp/ca.crt")
"$bin" session create "${tls[@]}" --tls-cert "$tmp/client.crt" --tls-key "$tmp/client.key" \
  --id-only >"$tmp/s2.txt" 2>"$tmp/e2.txt"
check "mTLS: a client with a certificate from the CA is served" test -s "$tmp/s2.txt"
"$bin" session create "${tls[@]}" --id-only >/dev/null 2>&1
check "mTLS: a client without a certificate is refused" test $? -ne 0
"$bin" session create "${tls[@]}" --tls-cert "$tmp/stranger.crt" --tls-key "$tmp/stranger.key" \
  --id-only >/dev/null 2>&1
check "mTLS: a certificate from another CA is refused" test $? -ne 0
"$bin" remesh "$data/cylinder.obj" -o "$tmp/r2.obj" "${tls[@]}" --tls-cert "$tmp/client.crt" \
  --tls-key "$tmp/client.key" --quiet 2>"$tmp/e_remesh2.txt"
check "mTLS: remesh --server with a client certificate writes the result" test -s "$tmp/r2.obj"
"$bin" remesh "$data/cylinder.obj" -o "$tmp/r3.obj" "${tls[@]}" --quiet 2>/dev/null
check "mTLS: remesh --server without a client certificate is refused" test ! -s "$tmp/r3.obj"
finish
