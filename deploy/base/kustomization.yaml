# acsmesh on Kubernetes: kubectl apply -k deploy/overlays/example (docs/deployment.md).
# Written for kustomize v2 (kubectl 1.20, Debian's kubernetes-client) and v5 alike.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
commonLabels:
  app.kubernetes.io/part-of: acsmesh
resources:
  - configmap.yaml
  - state-pvc.yaml
  - deployment.yaml
  - service.yaml
  - hpa.yaml
  - pdb.yaml
  - envoy-configmap.yaml
  - envoy-deployment.yaml
  - envoy-service.yaml
