# Larger pods for big scans: more memory for sessions, more cores for one remesh.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: acsmesh-server
spec:
  replicas: 3
  template:
    spec:
      containers:
        - name: acsmesh-server
          resources:
            requests: {cpu: "2", memory: 4Gi}
            limits: {cpu: "8", memory: 12Gi}
