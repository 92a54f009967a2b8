#!/usr/bin/env bash
# Kubernetes manifests, offline (no cluster): `kubectl kustomize deploy/overlays/example` must
# render, and the rendered objects must pass tests/integration/check_k8s_manifests.py (native
# gRPC probes, preStop, grace > drain + longest remesh, shared RWX state volume, Envoy ring
# hash on x-session-id, ...). The checker must also reject broken variants, so it can fail.
# Usage: deploy_manifests_test.sh ACSMESH_BINARY TEST_DATA_DIR
source "$(dirname "$0")/harness.bash" "$@"
root=$(cd "$(dirname "$0")/../.." && pwd)
checker=$(dirname "$0")/check_k8s_manifests.py
if ! command -v kubectl >/dev/null; then
  echo "SKIP: kubectl is needed (scripts/setup.sh installs Debian's kubernetes-client when none is present)"
  exit 0
fi
if ! "$py" -c "import yaml" 2>/dev/null; then
  echo "SKIP: python3-yaml is needed (scripts/setup.sh installs it)"
  exit 0
fi
kubectl version --client 2>/dev/null | head -1

kubectl kustomize "$root/deploy/overlays/example" >"$tmp/all.yaml" 2>"$tmp/kustomize.err"
check "kustomize build of the example overlay" test $? -eq 0
grep -v "^# Warning: .* is deprecated" "$tmp/kustomize.err"
"$py" "$checker" <"$tmp/all.yaml"
check "rendered manifests pass the checks" test $? -eq 0
check "overlay applied: namespace, image, tokens secret" grep -q \
  "image: registry.example.com/acsmesh/acsmesh-server:0.1.0" "$tmp/all.yaml"
kubectl kustomize "$root/deploy/base" >"$tmp/base.yaml" 2>/dev/null
check "the base renders on its own" grep -q "kind: HorizontalPodAutoscaler" "$tmp/base.yaml"

# Broken variants the checker must reject.
rejects() {  # rejects NAME SED-EXPRESSION
  sed "$2" "$tmp/all.yaml" >"$tmp/broken.yaml"
  ! cmp -s "$tmp/all.yaml" "$tmp/broken.yaml" && ! "$py" "$checker" <"$tmp/broken.yaml" >"$tmp/broken.out"
}
check "rejects a grace period shorter than the longest remesh" \
  rejects grace 's/terminationGracePeriodSeconds: 660/terminationGracePeriodSeconds: 300/'
check "rejects a non-gRPC readiness probe" rejects probe '0,/grpc:$/s//tcpSocket:/'
check "rejects a ReadWriteOnce state volume" rejects rwo 's/ReadWriteMany/ReadWriteOnce/'
check "rejects Envoy without ring hash" rejects ringhash 's/lb_policy: RING_HASH/lb_policy: ROUND_ROBIN/'
check "rejects hashing another header" rejects header 's/header_name: x-session-id/header_name: x-request-id/'
finish
