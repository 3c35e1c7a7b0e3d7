"""Checks the objects of `kubectl kustomize deploy/k8s` (on stdin) against each other and against
docker/Dockerfile (argv[1]): a single Recreate master on a PVC behind a Service, workers that
connect to that Service, requests and probes on every container, the image's numeric user, the
master's metrics port on its container and Service and in its pod's prometheus.io annotations,
JSON logs from both; a NetworkPolicy that lets only the workers reach the master's ZeroMQ port and
only Prometheus its metrics port; and CURVE: each key flag names a file of a Secret the pod mounts whole, which
the Secrets made by deploy/k8s/curve-secrets.sh (argv[2], from the keys in argv[3]) hold, with the
right key in it."""
import base64
import os
import re
import sys

import yaml

objects = {(o["kind"], o["metadata"]["name"]): o for o in yaml.safe_load_all(sys.stdin) if o}
dockerfile = open(sys.argv[1]).read()
with open(sys.argv[2]) as f:
    secrets = {o["metadata"]["name"]: o for o in yaml.safe_load_all(f) if o}
keydir = sys.argv[3]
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
policy = get("NetworkPolicy", "longjump-master")
get("PersistentVolumeClaim", "longjump-results")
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
service_ports = {p["name"]: p for p in service["spec"]["ports"]}
container_ports = {p["name"]: p["containerPort"] for p in mc["ports"]}
port = service_ports.get("zmq", {}).get("port")
check(flag(mc["args"], "--bind") == f"tcp://0.0.0.0:{port}", "master binds the Service port")
check(container_ports.get("zmq") == port, "master: containerPort zmq = Service port")
for name, service_port in service_ports.items():
    check(service_port.get("targetPort") in container_ports, f"Service port {name}: a named port")
metrics = flag(mc["args"], "--metrics") or ":"
metrics_port = int(metrics.rsplit(":", 1)[1] or 0)
check(metrics.startswith("0.0.0.0:"), "master: --metrics on every interface of the pod")
check(container_ports.get("metrics") == metrics_port, "master: containerPort metrics = --metrics")
check(service_ports.get("metrics", {}).get("targetPort") == "metrics", "Service: a metrics port")
annotations = master_pod["metadata"].get("annotations", {})
check(annotations.get("prometheus.io/scrape") == "true", "master pod: prometheus.io/scrape")
check(annotations.get("prometheus.io/port") == str(metrics_port), "master pod: prometheus.io/port")
check(annotations.get("prometheus.io/path") == "/metrics", "master pod: prometheus.io/path")
check("annotations" not in service["metadata"], "Service: not annotated (scraped twice)")
(wc,) = worker_pod["spec"]["containers"]
check(flag(wc["args"], "--connect") == f"tcp://{service['metadata']['name']}:{port}",
      "workers connect to the Service")
for name, container in (("master", mc), ("worker", wc)):
    check(flag(container["args"], "--log-format") == "json", f"{name}: --log-format=json")

user = int(re.search(r"^USER (\d+)", dockerfile, re.M).group(1))
for name, pod, container in (("master", master_pod, mc), ("worker", worker_pod, wc)):
    requests = container.get("resources", {}).get("requests", {})
    check({"cpu", "memory"} <= requests.keys(), f"{name}: cpu and memory requests")
    check("readinessProbe" in container, f"{name}: a readiness probe")
    security = pod["spec"].get("securityContext", {})
    check(security.get("runAsNonRoot") is True, f"{name}: runAsNonRoot")
    # Pod Security "restricted": the runtime's seccomp profile, no capabilities.
    check(security.get("seccompProfile", {}).get("type") == "RuntimeDefault",
          f"{name}: seccompProfile RuntimeDefault")
    check(container.get("securityContext", {}).get("capabilities", {}).get("drop") == ["ALL"],
          f"{name}: capabilities drop ALL")
    # The base's image tag is `latest`, which Kubernetes would otherwise always pull.
    check(container.get("imagePullPolicy") == "IfNotPresent", f"{name}: imagePullPolicy IfNotPresent")
    check(security.get("runAsUser") == user, f"{name}: runAsUser {user}, the image's USER")
check("livenessProbe" in mc, "master: a liveness probe")
# A stuck master's ZeroMQ port still accepts connections: liveness must ask its event loop.
live = mc.get("livenessProbe", {}).get("httpGet", {})
check(live.get("path") == "/healthz", "master: liveness is GET /healthz")
named_ports = {p["name"]: p["containerPort"] for p in mc.get("ports", [])}
metrics_flag = flag(mc["args"], "--metrics") or ""
check(str(named_ports.get(live.get("port"), live.get("port"))) == metrics_flag.rsplit(":", 1)[-1],
      f"master: liveness probes the --metrics port ({metrics_flag})")

# The NetworkPolicy: it selects the master's pods, not the workers', and lets in nothing but the
# workers on the ZeroMQ port and Prometheus on the metrics port (named ports of the container).
def selects(selector, labels):
    if set(selector) - {"matchLabels", "matchExpressions"}:
        return False
    ok = selector.get("matchLabels", {}).items() <= labels.items()
    for e in selector.get("matchExpressions", []):
        ok = ok and e["operator"] == "In" and labels.get(e["key"]) in e["values"]
    return ok


pspec = policy.get("spec", {})
master_labels = master_pod["metadata"]["labels"]
worker_labels = worker_pod["metadata"]["labels"]
check(selects(pspec.get("podSelector", {}), master_labels), "NetworkPolicy: selects the master")
check(not selects(pspec.get("podSelector", {}), worker_labels), "NetworkPolicy: not the workers")
check(pspec.get("policyTypes") == ["Ingress"], "NetworkPolicy: policyTypes [Ingress]")
rules = {}
for rule in pspec.get("ingress", []):
    ports = [p.get("port") for p in rule.get("ports", [])]
    check(len(ports) == 1 and ports[0] in container_ports, "NetworkPolicy: one named port a rule")
    check(rule.get("from"), "NetworkPolicy: every rule names its sources")
    rules[ports[0] if ports else None] = rule.get("from", [])
check(set(rules) == {"zmq", "metrics"}, f"NetworkPolicy: rules for zmq and metrics only ({set(rules)})")
zmq_from = rules.get("zmq", [])
check(len(zmq_from) == 1 and set(zmq_from[0]) == {"podSelector"} and
      selects(zmq_from[0]["podSelector"], worker_labels) and
      not selects(zmq_from[0]["podSelector"], master_labels),
      "NetworkPolicy: zmq from the workers' pods alone, in the run's namespace")
prometheus = {"app.kubernetes.io/name": "prometheus"}
metrics_from = rules.get("metrics", [])
check(len(metrics_from) == 1 and selects(metrics_from[0].get("podSelector", {}), prometheus) and
      not selects(metrics_from[0].get("podSelector", {}), worker_labels),
      "NetworkPolicy: metrics from Prometheus's pods alone (app.kubernetes.io/name: prometheus)")


def secret_file(pod, container, path):
    """The Secret and key behind `path` in `container`, or None: a whole-Secret mount of its dir."""
    volumes = {v["name"]: v for v in pod["spec"]["volumes"]}
    for m in container.get("volumeMounts", []):
        volume = volumes.get(m["name"], {})
        if m["mountPath"] == os.path.dirname(path) and "secret" in volume and "subPath" not in m:
            return volume["secret"]["secretName"], os.path.basename(path)
    return None


def key_text(name, key):
    data = secrets.get(name, {}).get("data", {})
    return base64.b64decode(data[key]).decode() if key in data else None


def file_text(*parts):
    with open(os.path.join(keydir, *parts)) as f:
        return f.read()


# CURVE: which file each flag names, and what the Secret must hold there.
for name, pod, container, option, want in (
        ("master", master_pod, mc, "--curve-secret-key", file_text("master", "secret.key")),
        ("worker", worker_pod, wc, "--curve-server-key", file_text("master", "public.key")),
        ("worker", worker_pod, wc, "--curve-secret-key", file_text("worker", "secret.key"))):
    path = flag(container["args"], option)
    found = secret_file(pod, container, path) if path else None
    check(found is not None, f"{name}: {option} a file of a mounted Secret")
    if found:
        check(key_text(*found) == want, f"{name}: {option} {path}: Secret {found[0]} holds it")
authorized = flag(mc["args"], "--curve-authorized")
mount = next((m for m in mc["volumeMounts"] if m["mountPath"] == authorized), None)
volume = next((v for v in master_pod["spec"]["volumes"] if mount and v["name"] == mount["name"]), {})
allowed = volume.get("secret", {}).get("secretName")
check(mount is not None and "subPath" not in mount and allowed is not None,
      "master: --curve-authorized a whole Secret (updated in the running pod)")
check(key_text(allowed, "workers.key") == file_text("worker", "public.key"),
      "master: the allow-list Secret holds the workers' public key")
check(not any("--insecure" in a for a in mc["args"] + wc["args"]), "no --insecure")
for name, pod in (("master", master_pod), ("worker", worker_pod)):
    for v in pod["spec"]["volumes"]:
        if "secret" in v:
            check(v["secret"].get("defaultMode") == 0o440, f"{name}: {v['name']} files mode 0440")
    check(pod["spec"].get("securityContext", {}).get("fsGroup") == user,
          f"{name}: fsGroup {user}, to read the key files")
for secret in secrets.values():
    check(not any(k.startswith(".") for k in secret.get("data", {})), "no hidden Secret keys")

for e in errors:
    print("kustomize output: expected " + e, file=sys.stderr)
sys.exit(1 if errors else 0)
