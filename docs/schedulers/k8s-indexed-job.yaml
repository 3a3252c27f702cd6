# A cosim sweep as a Kubernetes Indexed Job: pod k of `completions` runs shard k
# (JOB_COMPLETION_INDEX, which Kubernetes sets in every pod of an Indexed Job); the count is the
# Job's `completions`, stated again as --shard-count (a pod is not told it, and cosim refuses an
# index not below the count, exit 2). The shards go to a volume every pod shares; the merge is a
# second Job, applied once the sweep has completed:
#   kubectl apply -f k8s-indexed-job.yaml -l part=sweep
#   kubectl wait --for=condition=complete job/cosim-sweep --timeout=24h
#   kubectl apply -f k8s-indexed-job.yaml -l part=merge
# The image holds cosim on the PATH and your repository (its scenarios and URDFs) in /repo;
# change the grid (--vary), `completions` and --shard-count to yours, keeping the two equal.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: cosim-out
  labels:
    part: sweep
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 1Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: cosim-sweep
  labels:
    part: sweep
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 4
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: sweep
          image: ghcr.io/your-org/cosim:latest # set me
          workingDir: /repo
          resources:
            requests:
              cpu: "2"
          command: ["sh", "-c"]
          args: ["cosim sweep scenarios/straight.toml --vary speed=0.2:0.8:0.2 --vary mu=0.3,0.4 --shard k8s --shard-count 4 --out out/sweep"]
          volumeMounts:
            - name: out
              mountPath: /repo/out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: cosim-out
---
apiVersion: batch/v1
kind: Job
metadata:
  name: cosim-sweep-merge
  labels:
    part: merge
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: ghcr.io/your-org/cosim:latest # set me
          workingDir: /repo
          command: ["sh", "-c"]
          args: ["cosim sweep-merge out/sweep out/sweep/sweep.shard-*-of-4.csv"]
          volumeMounts:
            - name: out
              mountPath: /repo/out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: cosim-out
