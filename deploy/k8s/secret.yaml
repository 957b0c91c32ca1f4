# CURVE keys. Do not fill this file in by hand and commit it: create the Secret from the key
# files written by `dronerl keygen` (see docs/operations.md, "Keys"):
#   kubectl create secret generic dronerl-keys --from-file=learner.secret=keys/learner.secret \
#     --from-file=learner.public=keys/learner.public --from-file=worker.secret=keys/worker.secret \
#     --from-file=relay.secret=keys/relay.secret --from-file=relay.public=keys/relay.public \
#     --from-file=allowed_keys=keys/allowed_keys
# This manifest documents its shape (the key names the pods mount); its values are placeholders
# that fail at start-up ("not a 40-character Z85 CURVE key") if applied unchanged.
apiVersion: v1
kind: Secret
metadata:
  name: dronerl-keys
  labels: {app.kubernetes.io/name: dronerl}
type: Opaque
stringData:
  learner.secret: "REPLACE with keys/learner.secret from dronerl keygen --name learner"
  learner.public: "REPLACE with keys/learner.public"
  worker.secret: "REPLACE with keys/worker.secret from dronerl keygen --name worker"
  relay.secret: "REPLACE with keys/relay.secret from dronerl keygen --name relay"
  relay.public: "REPLACE with keys/relay.public"
  allowed_keys: "REPLACE with the worker's, the relay's and the operator's public keys, one per line"
