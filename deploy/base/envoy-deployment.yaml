apiVersion: apps/v1
kind: Deployment
metadata:
  name: acsmesh-envoy
  labels:
    app.kubernetes.io/name: acsmesh-envoy
spec:
  replicas: 2  # every Envoy hashes the same way: a session maps to one pod through either
  selector:
    matchLabels:
      app.kubernetes.io/name: acsmesh-envoy
  template:
    metadata:
      labels:
        app.kubernetes.io/name: acsmesh-envoy
    spec:
      terminationGracePeriodSeconds: 660
      containers:
        - name: envoy
          image: envoyproxy/envoy:v1.28-latest
          args: ["-c", "/etc/envoy/envoy.yaml", "--log-level", "info"]
          ports:
            - {name: grpc-tls, containerPort: 8443}
          resources:
            requests: {cpu: 250m, memory: 128Mi}
            limits: {cpu: "2", memory: 512Mi}
          readinessProbe:
            tcpSocket: {port: 8443}
            periodSeconds: 5
          livenessProbe:
            tcpSocket: {port: 8443}
            periodSeconds: 10
          securityContext:
            allowPrivilegeEscalation: false
            runAsNonRoot: true
            runAsUser: 101
          volumeMounts:
            - {name: config, mountPath: /etc/envoy, readOnly: true}
            - {name: tls, mountPath: /etc/envoy-tls, readOnly: true}
      volumes:
        - name: config
          configMap: {name: acsmesh-envoy}
        - name: tls
          secret: {secretName: acsmesh-tls}
