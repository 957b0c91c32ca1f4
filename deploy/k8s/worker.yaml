# The worker pool: `replicas` is the number of workers (kubectl scale deployment/dronerl-worker
# --replicas=N). A worker needs only the learner's address and its keys; it gets the config
# from the learner. Workers join at the next policy version and leave without stopping training.
# Each takes its weights from its node's relay (relay.yaml, a DaemonSet with hostPort 5560), at
# the node's address from the downward API (status.hostIP), so the learner sends one weights
# copy per node; hello, heartbeats and rollouts go to the learner's Service directly.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: dronerl-worker
  labels: {app.kubernetes.io/name: dronerl, app.kubernetes.io/component: worker}
spec:
  replicas: 4
  selector:
    matchLabels: {app.kubernetes.io/name: dronerl, app.kubernetes.io/component: worker}
  template:
    metadata:
      labels: {app.kubernetes.io/name: dronerl, app.kubernetes.io/component: worker}
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: worker
          image: dronerl:0.1.0
          # tini (the image's init) is PID 1: it hands SIGTERM to the worker and reaps zombies.
          command: [/usr/bin/tini, --, /usr/local/bin/dronerl-worker]
          # $(NODE_IP) is expanded by Kubernetes from the env below.
          args: [--learner, "tcp://dronerl-learner:5555", --envs, "16",
                 --server-public-key, /etc/dronerl/keys/learner.public,
                 --secret-key, /etc/dronerl/keys/worker.secret,
                 --weights-endpoint, "tcp://$(NODE_IP):5560",
                 --weights-server-public-key, /etc/dronerl/keys/relay.public]
          env:
            - name: NODE_IP  # the node's address: its relay's hostPort listens there
              valueFrom:
                fieldRef: {fieldPath: status.hostIP}
          resources:
            requests: {cpu: "1", memory: 512Mi}
            limits: {memory: 1Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          volumeMounts:
            - {name: keys, mountPath: /etc/dronerl/keys, readOnly: true}
      volumes:
        - name: keys
          secret:
            secretName: dronerl-keys
            defaultMode: 0440  # group = fsGroup, so the non-root user reads it
            optional: false  # the default, said: podman kube play 4.3 crashes where it is unset
            items:
              - {key: learner.public, path: learner.public}
              - {key: worker.secret, path: worker.secret}
              - {key: relay.public, path: relay.public}
