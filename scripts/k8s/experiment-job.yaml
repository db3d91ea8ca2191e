# A dingdent experiment as a Kubernetes Indexed Job (docs/deployment.md): 4 pods, each one
# shard (JOB_COMPLETION_INDEX is 0-based, like --shard's K), writing to a shared volume; then
# the merge Job below, started once this one has completed:
#
#   kubectl apply -f scripts/k8s/experiment-job.yaml
#   kubectl wait --for=condition=complete --timeout=2h job/dingdent-experiment
#   kubectl apply -f scripts/k8s/merge-job.yaml
#
# The image holds the dingdent binary and the scans (or mounts them); the PersistentVolumeClaim
# "dingdent-results" (ReadWriteMany) is shared by every pod and the merge.
apiVersion: batch/v1
kind: Job
metadata:
  name: dingdent-experiment
spec:
  completionMode: Indexed
  completions: 4          # N: keep equal to SHARDS below
  parallelism: 4
  backoffLimitPerIndex: 1 # a retried pod resumes its shard's finished runs
  maxFailedIndexes: 0
  podFailurePolicy:       # exit 2 is bad input or configuration: retrying will not help
    rules:
      - action: FailIndex
        onExitCodes: {containerName: shard, operator: In, values: [2]}
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: dingdent:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec dingdent -q experiment /srv/dingdent/config/experiments/cluster_check.yaml
              --shard "$JOB_COMPLETION_INDEX/$SHARDS" --jobs 2
              --output "/results/cluster_check/shard-$JOB_COMPLETION_INDEX"
          env:
            - name: SHARDS
              value: "4"
          resources:
            requests: {cpu: "2", memory: 4Gi}
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: dingdent-results}
