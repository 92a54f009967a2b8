# Scaling moves about 1/N of the sessions to another pod (consistent hashing); they resume from
# the shared state directory. Scale-down is slow so that sessions do not bounce.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: acsmesh-server
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: acsmesh-server}
  minReplicas: 2
  maxReplicas: 8
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 600
      policies: [{type: Pods, value: 1, periodSeconds: 300}]
