# The clients' address: TLS gRPC on 443. L4 in front of Envoy is fine: Envoy, not kube-proxy,
# picks the acsmesh pod per call.
apiVersion: v1
kind: Service
metadata:
  name: acsmesh
spec:
  type: LoadBalancer
  selector:
    app.kubernetes.io/name: acsmesh-envoy
  ports:
    - {name: grpc-tls, port: 443, targetPort: 8443, protocol: TCP, appProtocol: grpc}
