"""Checks the objects of `kubectl kustomize deploy/k8s` (on stdin) against each other and against
docker/Dockerfile (argv[1]): a single Recreate master on a PVC behind a Service, workers that
connect to that Service, requests and probes on every container, the image's numeric user."""
import re
import sys

import yaml

objects = {(o["kind"], o["metadata"]["name"]): o for o in yaml.safe_load_all(sys.stdin) if o}
dockerfile = open(sys.argv[1]).read()
errors = []


def check(ok, what):
    if not ok:
        errors.append(what)


def get(kind, name):
    found = objects.get((kind, name))
    check(found is not None, f"a {kind} {name}")
    return found or {}


def flag(args, name):
    return next((a.split("=", 1)[1] for a in args if a.startswith(name + "=")), None)


master = get("Deployment", "longjump-master")
worker = get("Deployment", "longjump-worker")
service = get("Service", "longjump-master")
get("PersistentVolumeClaim", "longjump-results")
get("Secret", "longjump-curve-keys")
if errors:
    sys.exit("\n".join("kustomize output: expected " + e for e in errors))

check(master["spec"].get("replicas") == 1, "master: replicas 1")
check(master["spec"].get("strategy", {}).get("type") == "Recreate", "master: Recreate strategy")
master_pod = master["spec"]["template"]
worker_pod = worker["spec"]["template"]
selector = service["spec"]["selector"]
check(selector.items() <= master_pod["metadata"]["labels"].items(), "Service selects the master")
check(not selector.items() <= worker_pod["metadata"]["labels"].items(), "Service not the workers")

claims = [v["persistentVolumeClaim"]["claimName"] for v in master_pod["spec"]["volumes"]
          if "persistentVolumeClaim" in v]
check(claims == ["longjump-results"], "master: the PVC as a volume")
(mc,) = master_pod["spec"]["containers"]
check(any(m["mountPath"] == "/data" for m in mc["volumeMounts"]), "master: results at /data")
check("--resume-if-present" in mc["args"], "master: --resume-if-present")
port = service["spec"]["ports"][0]["port"]
check(flag(mc["args"], "--bind") == f"tcp://0.0.0.0:{port}", "master binds the Service port")
check(mc["ports"][0]["containerPort"] == port, "master: containerPort = Service port")
(wc,) = worker_pod["spec"]["containers"]
check(flag(wc["args"], "--connect") == f"tcp://{service['metadata']['name']}:{port}",
      "workers connect to the Service")

user = int(re.search(r"^USER (\d+)", dockerfile, re.M).group(1))
for name, pod, container in (("master", master_pod, mc), ("worker", worker_pod, wc)):
    requests = container.get("resources", {}).get("requests", {})
    check({"cpu", "memory"} <= requests.keys(), f"{name}: cpu and memory requests")
    check("readinessProbe" in container, f"{name}: a readiness probe")
    security = pod["spec"].get("securityContext", {})
    check(security.get("runAsNonRoot") is True, f"{name}: runAsNonRoot")
    check(security.get("runAsUser") == user, f"{name}: runAsUser {user}, the image's USER")
check("livenessProbe" in mc, "master: a liveness probe")

for e in errors:
    print("kustomize output: expected " + e, file=sys.stderr)
sys.exit(1 if errors else 0)
