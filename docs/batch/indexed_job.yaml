# labanseg batch as a Kubernetes Indexed Job: pod I segments shard I of `completions` (labanseg
# reads JOB_COMPLETION_INDEX; Kubernetes does not export the count, so --shard-count repeats
# `completions`). Every pod mounts the library's volume and writes into the same folder on it.
#
#   kubectl apply -f docs/batch/indexed_job.yaml
#   kubectl wait --for=condition=complete job/labanseg-cmu --timeout=2h
#   kubectl run labanseg-merge --rm -i --restart=Never --image=registry.example.org/labanseg:0.1.0 \
#     --overrides='{"spec": {"volumes": [{"name": "library", "persistentVolumeClaim": {"claimName": "mocap-library"}}],
#       "containers": [{"name": "merge", "image": "registry.example.org/labanseg:0.1.0",
#       "command": ["labanseg", "batch", "--merge", "/data/cmu.segments"],
#       "volumeMounts": [{"name": "library", "mountPath": "/data"}]}]}}'
#
# Exit code 2 (some takes failed, each in the shard's summary with its error) is taken as
# success, so that Kubernetes does not retry a pod whose takes cannot be read; a pod that dies
# (evicted, OOM) is retried and resumes where it stopped.
apiVersion: batch/v1
kind: Job
metadata:
  name: labanseg-cmu
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimit: 32
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: labanseg
          image: registry.example.org/labanseg:0.1.0
          command:
            - sh
            - -c
            - labanseg batch /data/cmu --out /data/cmu.segments --shard-count 16 --jobs 1 --threads 2; rc=$?; [ $rc -eq 0 ] || [ $rc -eq 2 ]
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {memory: 2Gi}
          volumeMounts:
            - name: library
              mountPath: /data
      volumes:
        - name: library
          persistentVolumeClaim:
            claimName: mocap-library
