# The learner: one pod (it owns the weights and the run directory), a volume for the run
# directory so a restarted pod resumes from its newest checkpoint, and a Service naming its
# three ports for the workers and status clients.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: dronerl-run
  labels: {app.kubernetes.io/name: dronerl}
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests:
      storage: 10Gi
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: dronerl-learner
  labels: {app.kubernetes.io/name: dronerl, app.kubernetes.io/component: learner}
spec:
  replicas: 1  # exactly one learner
  strategy:
    type: Recreate  # never two learners on one run directory
  selector:
    matchLabels: {app.kubernetes.io/name: dronerl, app.kubernetes.io/component: learner}
  template:
    metadata:
      labels: {app.kubernetes.io/name: dronerl, app.kubernetes.io/component: learner}
      # Prometheus's Kubernetes discovery scrapes GET /metrics here. The learner serves it on
      # cluster.metrics_port, on loopback while security is on unless cluster.metrics_bind_host
      # says otherwise (docs/operations.md, "Prometheus metrics").
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: learner
          image: dronerl:0.1.0
          # --resume only when the volume holds a checkpoint (a restarted or moved pod): the
          # learner refuses --resume on an empty run directory.
          # tini (the image's init) is PID 1: it hands SIGTERM to the learner and reaps zombies.
          command: [/usr/bin/tini, --, /bin/sh, -c]
          args:
            - |
              set -- --config /etc/dronerl/config/config.yaml --run-dir /var/lib/dronerl/run
              if ls /var/lib/dronerl/run/checkpoints/checkpoint-* > /dev/null 2>&1; then
                set -- "$@" --resume
              fi
              exec /usr/local/bin/dronerl-learner "$@"
          ports:
            - {name: control, containerPort: 5555, protocol: TCP}
            - {name: weights, containerPort: 5556, protocol: TCP}
            - {name: status, containerPort: 5557, protocol: TCP}
            - {name: metrics, containerPort: 9464, protocol: TCP}
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {memory: 4Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: [ALL]}
          volumeMounts:
            # The ConfigMap as a directory, not a subPath file: a subPath mount never sees an
            # edited ConfigMap (and podman kube play 4.3 mounts a subPath as a directory).
            - {name: config, mountPath: /etc/dronerl/config, readOnly: true}
            - {name: keys, mountPath: /etc/dronerl/keys, readOnly: true}
            - {name: run, mountPath: /var/lib/dronerl/run}
      volumes:
        - name: config
          configMap: {name: dronerl-config}
        - name: keys
          secret:
            secretName: dronerl-keys
            defaultMode: 0440  # group = fsGroup, so the non-root user reads it
            optional: false  # the default, said: podman kube play 4.3 crashes where it is unset
            items:
              - {key: learner.secret, path: learner.secret}
              - {key: learner.public, path: learner.public}
              - {key: allowed_keys, path: allowed_keys}
        - name: run
          persistentVolumeClaim: {claimName: dronerl-run}
---
apiVersion: v1
kind: Service
metadata:
  name: dronerl-learner
  labels: {app.kubernetes.io/name: dronerl, app.kubernetes.io/component: learner}
spec:
  selector: {app.kubernetes.io/name: dronerl, app.kubernetes.io/component: learner}
  ports:
    - {name: control, port: 5555, targetPort: control, protocol: TCP}
    - {name: weights, port: 5556, targetPort: weights, protocol: TCP}
    - {name: status, port: 5557, targetPort: status, protocol: TCP}
