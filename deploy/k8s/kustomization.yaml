# A kustomize base: one master (results and checkpoints on a PVC), workers that `kubectl scale`
# resizes. Render with `kubectl kustomize deploy/k8s`, apply with `kubectl apply -k deploy/k8s`;
# set the image and the run in an overlay (README "Kubernetes"). Only fields that kustomize 2.0.3
# (Debian 12's kubectl 1.20) knows are used.
commonLabels:
  app.kubernetes.io/part-of: longjump
resources:
  - curve-keys.yaml
  - master.yaml
  - workers.yaml
images:
  - name: longjump
    newTag: latest
