# kubectl apply -k deploy/k8s  (after creating the dronerl-keys Secret from real key files)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - configmap.yaml
  - learner.yaml
  - relay.yaml
  - worker.yaml
images:
  - name: dronerl
    newTag: 0.1.0
