# A kustomize base: one master (results and checkpoints on a PVC), workers that `kubectl scale`
# resizes. Render with `kubectl kustomize deploy/k8s`, apply with `kubectl apply -k deploy/k8s`;
# set the image and the run in an overlay (README "Kubernetes"). Only fields that kustomize 2.0.3
# (Debian 12's kubectl 1.20) knows are used.
# The CURVE keys are three Secrets that are not part of the base, since keys must not live in a
# repository: make them with `deploy/k8s/curve-secrets.sh KEYDIR | kubectl apply -f -` before the
# pods can start (README "Kubernetes").
commonLabels:
  app.kubernetes.io/part-of: longjump
resources:
  - master.yaml
  - workers.yaml
  - networkpolicy.yaml
images:
  - name: longjump
    newTag: latest
