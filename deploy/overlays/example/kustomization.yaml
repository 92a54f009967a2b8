# Example overlay: kubectl kustomize deploy/overlays/example | kubectl apply -f -
# Before applying: push the image (docker/Dockerfile) and set it below, put real tokens in
# tokens.txt (not this example file), and create the TLS secret of the Envoy listener:
#   kubectl -n acsmesh create secret tls acsmesh-tls --cert=server.crt --key=server.key
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: acsmesh
# "bases" (not a directory under "resources") so that kustomize v2 (kubectl 1.20) reads it too.
bases:
  - ../../base
resources:
  - namespace.yaml
images:
  - name: acsmesh
    newName: registry.example.com/acsmesh/acsmesh-server
    newTag: "0.1.0"
secretGenerator:
  - name: acsmesh-tokens
    files:
      - tokens.txt=tokens.example.txt
configMapGenerator:
  - name: acsmesh-server
    behavior: merge
    literals:
      - ACSMESH_MAX_SESSIONS=128
patchesStrategicMerge:
  - server-resources.yaml
