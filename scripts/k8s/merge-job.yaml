# The merge after scripts/k8s/experiment-job.yaml has completed (docs/deployment.md): the four
# shard folders into /results/cluster_check/merged; a missing shard fails the Job (exit 2).
apiVersion: batch/v1
kind: Job
metadata:
  name: dingdent-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: dingdent:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              cd /results/cluster_check &&
              exec dingdent -q merge shard-0 shard-1 shard-2 shard-3 --output merged
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: dingdent-results}
