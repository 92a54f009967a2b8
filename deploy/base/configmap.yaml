# acsmesh-server settings (each flag also reads ACSMESH_<NAME>; docs/service.md).
# Timing contract: the longest remesh must fit in ACSMESH_GRACE_PERIOD, and the pod's
# terminationGracePeriodSeconds must exceed preStop sleep + ACSMESH_DRAIN_DELAY +
# ACSMESH_GRACE_PERIOD (checked by tests/integration/k8s_manifests_test.sh).
apiVersion: v1
kind: ConfigMap
metadata:
  name: acsmesh-server
data:
  ACSMESH_LISTEN: "0.0.0.0:50051"
  ACSMESH_STATE_DIR: /var/lib/acsmesh
  ACSMESH_LOG_FORMAT: json
  ACSMESH_MAX_SESSIONS: "64"
  ACSMESH_MEMORY_BUDGET: "4294967296"
  ACSMESH_WORKER_THREADS: "32"
  ACSMESH_ENGINE_THREADS: "0"
  ACSMESH_DRAIN_DELAY: "5"
  ACSMESH_GRACE_PERIOD: "600"
  ACSMESH_TOKENS_FILE: /etc/acsmesh/tokens/tokens.txt
