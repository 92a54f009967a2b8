# Headless: Envoy resolves every pod IP (STRICT_DNS) and hashes sessions over them; a ClusterIP
# Service would balance per TCP connection, which pins each gRPC client to one pod.
apiVersion: v1
kind: Service
metadata:
  name: acsmesh-server
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: acsmesh-server
  ports:
    - {name: grpc, port: 50051, targetPort: 50051, protocol: TCP, appProtocol: grpc}
