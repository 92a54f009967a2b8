# The state directory every replica checkpoints sessions into (--state-dir): one volume shared
# by all pods (ReadWriteMany: NFS, CephFS, EFS, Filestore, ...), so the replica that inherits a
# session's hash range after a failover or a scale event loads it.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: acsmesh-state
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 50Gi
