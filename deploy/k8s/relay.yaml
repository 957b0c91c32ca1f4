# One dronerl-relay per node (a DaemonSet): it subscribes once to the learner's weights through
# the Service and republishes them on its node's port 5560 (a hostPort), where the worker pods
# of that node connect (worker.yaml: the node's address from the downward API, status.hostIP).
# The learner's link then carries one weights copy per node instead of one per worker pod;
# control traffic still goes from each worker to the Service. CURVE on both sides: towards the
# learner the relay is a client with the relay key pair (relay.public on the learner's
# allow-list), towards its workers a server with that pair and the workers' allow-list.
apiVersion: apps/v1
kind: DaemonSet
metadata:
  name: dronerl-relay
  labels: {app.kubernetes.io/name: dronerl, app.kubernetes.io/component: relay}
spec:
  selector:
    matchLabels: {app.kubernetes.io/name: dronerl, app.kubernetes.io/component: relay}
  updateStrategy:
    type: RollingUpdate  # a node's workers miss broadcasts only while its relay restarts
  template:
    metadata:
      labels: {app.kubernetes.io/name: dronerl, app.kubernetes.io/component: relay}
    spec:
      # Every node that may run workers needs its relay. To keep relays off other nodes, give
      # this pod spec and worker.yaml's the same nodeSelector (e.g. a node pool's label).
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: relay
          image: dronerl:0.1.0
          # tini (the image's init) is PID 1: it hands SIGTERM to the relay and reaps zombies.
          # --bind-host 0.0.0.0: the hostPort forwards to the pod's own address.
          command: [/usr/bin/tini, --, /usr/local/bin/dronerl-relay]
          args: [--learner-weights, "tcp://dronerl-learner:5556", --bind-host, 0.0.0.0,
                 --port, "5560",
                 --server-public-key, /etc/dronerl/keys/learner.public,
                 --secret-key, /etc/dronerl/keys/relay.secret,
                 --relay-secret-key, /etc/dronerl/keys/relay.secret,
                 --relay-public-key, /etc/dronerl/keys/relay.public,
                 --allowed-keys, /etc/dronerl/keys/allowed_keys]
          ports:
            - {name: weights, containerPort: 5560, hostPort: 5560, protocol: TCP}
          resources:
            # It copies one 76 KB message per update and holds a few per worker.
            requests: {cpu: 100m, memory: 64Mi}
            limits: {memory: 256Mi}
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
              - {key: relay.secret, path: relay.secret}
              - {key: relay.public, path: relay.public}
              - {key: allowed_keys, path: allowed_keys}
