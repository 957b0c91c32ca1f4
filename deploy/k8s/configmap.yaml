# The learner's config. Workers receive it from the learner in the welcome, so only the learner
# mounts it. The ports and key paths must match learner.yaml, worker.yaml and secret.yaml
# (tests/cluster/k8s_manifests_test.py checks them).
apiVersion: v1
kind: ConfigMap
metadata:
  name: dronerl-config
  labels: {app.kubernetes.io/name: dronerl}
data:
  config.yaml: |
    env:
      kind: drone
    train:
      num_envs: 64
    cluster:
      bind_host: 0.0.0.0
      control_port: 5555
      weights_port: 5556
      status_port: 5557
      # GET /metrics for Prometheus (learner.yaml's annotations); on all addresses, since its
      # scraper is another pod. It is read-only and carries no key material.
      metrics_port: 9464
      metrics_bind_host: 0.0.0.0
    security:
      enabled: true
      server_secret_key_file: /etc/dronerl/keys/learner.secret
      server_public_key_file: /etc/dronerl/keys/learner.public
      allowed_keys_file: /etc/dronerl/keys/allowed_keys
      # Status through the Service needs an allowed key (the operator's); see docs/operations.md.
      allow_loopback_status: false
