#!/usr/bin/env bash
# `kubectl kustomize deploy/k8s` renders the base, and its objects fit together (check_k8s.py).
set -euo pipefail
here=$(dirname "$0")
root=$here/../..
command -v kubectl >/dev/null || { echo "kubectl missing: deploy/install-deps.sh"; exit 1; }
rendered=$(kubectl kustomize "$root/deploy/k8s")
/usr/bin/python3 "$here/check_k8s.py" "$root/docker/Dockerfile" <<<"$rendered"
echo "deploy/k8s: ok"
