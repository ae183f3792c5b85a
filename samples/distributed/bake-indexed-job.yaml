# A bake spread over a Kubernetes Indexed Job: one pod per shard (JOB_COMPLETION_INDEX is the
# shard), all writing to a volume every pod mounts; then a Job that merges them.
#
#   kubectl apply -f bake-indexed-job.yaml
#   kubectl wait --for=condition=complete job/trillium-bake --timeout=24h
#   kubectl apply -f bake-merge-job.yaml   (the second document below, or: kubectl create -f - )
#
# The image must hold trillium and samples/distributed/ (for example a Debian 12 image with
# `cmake --install` of this repository); the PersistentVolumeClaim holds the scene and its assets.
# completions must equal the COUNT argument.
apiVersion: batch/v1
kind: Job
metadata:
  name: trillium-bake
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: bake
          image: registry.example.com/trillium:latest
          command: ["/opt/trillium/samples/distributed/bake-shard.sh",
                    "/assets/bunny.json", "/assets/out/bunny", "16", "--preset", "all-frequency"]
          resources:
            requests: {cpu: "16", memory: 8Gi}
          volumeMounts:
            - {name: assets, mountPath: /assets}
      volumes:
        - name: assets
          persistentVolumeClaim: {claimName: trillium-assets}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: trillium-bake-merge
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example.com/trillium:latest
          command: ["/opt/trillium/samples/distributed/merge.sh",
                    "/assets/out/bunny", "16", "/assets/bunny.glb"]
          volumeMounts:
            - {name: assets, mountPath: /assets}
      volumes:
        - name: assets
          persistentVolumeClaim: {claimName: trillium-assets}
