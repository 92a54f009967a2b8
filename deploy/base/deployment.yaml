apiVersion: apps/v1
kind: Deployment
metadata:
  name: acsmesh-server
  labels:
    app.kubernetes.io/name: acsmesh-server
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: acsmesh-server
  strategy:
    type: RollingUpdate
    rollingUpdate: {maxSurge: 1, maxUnavailable: 0}
  template:
    metadata:
      labels:
        app.kubernetes.io/name: acsmesh-server
    spec:
      # > preStop sleep (5) + ACSMESH_DRAIN_DELAY (5) + ACSMESH_GRACE_PERIOD (600, the longest
      # remesh we let finish): SIGKILL comes only after a draining pod had its full grace.
      terminationGracePeriodSeconds: 660
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: acsmesh-server
          image: acsmesh:dev
          imagePullPolicy: IfNotPresent
          ports:
            - {name: grpc, containerPort: 50051, protocol: TCP}
          envFrom:
            - configMapRef: {name: acsmesh-server}
          resources:
            # Memory limit above ACSMESH_MEMORY_BUDGET (sessions) plus the process itself.
            requests: {cpu: "1", memory: 2Gi}
            limits: {cpu: "4", memory: 6Gi}
          # Native gRPC probes (Kubernetes >= 1.24): grpc.health.v1 of the plaintext port.
          startupProbe:
            grpc: {port: 50051}
            periodSeconds: 2
            failureThreshold: 30
          readinessProbe:
            # NOT_SERVING from the first moment of a drain: the endpoint leaves the Service.
            grpc: {port: 50051, service: acsmesh.v1.Remesher}
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            # The whole server (""): fails only if the process stops answering, never when busy.
            grpc: {port: 50051}
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          lifecycle:
            preStop:
              # Let Envoy and the endpoints controller drop the pod before SIGTERM starts the
              # server's own drain (NOT_SERVING, --drain-delay, --grace-period).
              exec:
                command: ["sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          volumeMounts:
            - {name: state, mountPath: /var/lib/acsmesh}
            - {name: tokens, mountPath: /etc/acsmesh/tokens, readOnly: true}
            - {name: tmp, mountPath: /tmp}
      volumes:
        - name: state
          persistentVolumeClaim: {claimName: acsmesh-state}
        - name: tokens
          secret: {secretName: acsmesh-tokens}
        - name: tmp
          emptyDir: {}
