# Sharded axlelife run on Kubernetes (issue 10): a shared volume for the store, an Indexed Job
# with one shard per completion index, and a merge Job.
#
#   axlelife conditions routes/*.yaml --out plan.json      # on the volume, see README
#   kubectl apply -f indexed-job.yaml
#   kubectl wait --for=condition=complete job/axlelife-shards --timeout=24h
#   kubectl patch job axlelife-merge --type=merge -p '{"spec":{"suspend":false}}'
#
# The merge Job is created suspended and started by the patch once every shard completed.
#
# The shard count is `completions`; it is passed to the tasks as AXLELIFE_SHARDS and must be
# changed in both places together. JOB_COMPLETION_INDEX (0-based) is set by Kubernetes.
# `backoffLimitPerIndex` retries a failed shard alone; a retried shard skips what is stored.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: axlelife-store
spec:
  accessModes: [ReadWriteMany]     # every pod writes: needs an RWX class (NFS, CephFS, EFS, …)
  resources:
    requests:
      storage: 10Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: axlelife-shards
spec:
  completionMode: Indexed
  completions: 10
  parallelism: 10
  backoffLimitPerIndex: 3
  maxFailedIndexes: 10
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: ghcr.io/example/axlelife:0.1.0    # an image with the axlelife binary
          workingDir: /data                       # plan.json and the routes live here
          command: [axlelife, run-conditions, plan.json, --store, /data/store, --threads, "2"]
          env:
            - name: AXLELIFE_SHARDS
              value: "10"                          # = completions
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {cpu: "2", memory: 4Gi}
          volumeMounts:
            - {name: store, mountPath: /data}
      volumes:
        - name: store
          persistentVolumeClaim:
            claimName: axlelife-store
---
# Merge: created suspended; resume it after the shards completed (kubectl wait + patch above).
# It exits 2 and lists the missing condition ids if a shard did not finish.
apiVersion: batch/v1
kind: Job
metadata:
  name: axlelife-merge
spec:
  suspend: true
  completions: 1
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: ghcr.io/example/axlelife:0.1.0
          workingDir: /data
          command: [axlelife, merge, plan.json, --store, /data/store, --out, /data/reports]
          resources:
            requests: {cpu: "2", memory: 2Gi}
          volumeMounts:
            - {name: store, mountPath: /data}
      volumes:
        - name: store
          persistentVolumeClaim:
            claimName: axlelife-store
