# Segment-parallel encode as a Kubernetes Indexed Job: pod i encodes segment i
# (GOPS_PER_SEGMENT GOPs of 128 frames) into the shared volume; a second Job
# (below) joins the segments once the first has completed:
#   kubectl apply -f k8s-encode-job.yaml   # edit SEGMENTS, the image and the claim first
#   kubectl wait --for=condition=complete job/meshwave-encode
#   kubectl apply -f - <<<"$(sed -n '/^# concat/,$p' k8s-encode-job.yaml)"
apiVersion: batch/v1
kind: Job
metadata:
  name: meshwave-encode
spec:
  completionMode: Indexed
  completions: 8          # SEGMENTS: ceil(frames / (128 * GOPS_PER_SEGMENT))
  parallelism: 8
  backoffLimit: 4
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: encode
          image: registry.example/meshwave:latest   # an image with the meshwave tool
          resources:
            requests: {cpu: "2", memory: 4Gi}
            limits: {memory: 4Gi}   # the encoder reads the cgroup limit for its --max-memory default
          env:
            - {name: INPUT, value: /data/walk.pc2}
            - {name: GOPS_PER_SEGMENT, value: "4"}
            - {name: ENCODE_OPTIONS, value: "--quality 70"}
          command: ["/bin/bash", "-c"]
          args:
            - |
              set -euo pipefail
              frames=$(meshwave info --counts "$INPUT" | cut -d" " -f1)
              a=$((JOB_COMPLETION_INDEX * 128 * GOPS_PER_SEGMENT))
              b=$((a + 128 * GOPS_PER_SEGMENT < frames ? a + 128 * GOPS_PER_SEGMENT : frames))
              mkdir -p /data/parts
              meshwave encode "$INPUT" -o "/data/parts/part-$(printf %05d "$JOB_COMPLETION_INDEX").mwv" \
                --frames "$a:$b" --threads 2 $ENCODE_OPTIONS
          volumeMounts: [{name: data, mountPath: /data}]
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: meshwave-data}   # ReadWriteMany
---
# concat: run after meshwave-encode has completed.
apiVersion: batch/v1
kind: Job
metadata:
  name: meshwave-concat
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: concat
          image: registry.example/meshwave:latest
          command: ["/bin/bash", "-c", "meshwave concat /data/parts/part-*.mwv -o /data/walk.mwv"]
          volumeMounts: [{name: data, mountPath: /data}]
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: meshwave-data}
