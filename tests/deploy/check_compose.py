"""Checks the rendered docker/docker-compose.yml (`docker-compose config` on stdin).
   check_compose.py PRESET PROBLEM GENERATIONS SEED LOG_FORMAT
The arguments are the environment the config was rendered with ('' for unset): the master's
command, run through sh with the rendered environment, must pass exactly those set; both
services log in LOG_FORMAT (default text) and the master serves its metrics on an exposed port."""
import re
import subprocess
import sys

import yaml

config = yaml.safe_load(sys.stdin)
preset, problem, generations, seed, log_format = sys.argv[1:6]
log_format = log_format or "text"
errors = []


def check(ok, what):
    if not ok:
        errors.append(what)


services = config["services"]
check({"keys", "master", "worker"} <= services.keys(), "services keys, master and worker")
for name, service in services.items():
    # --scale worker=N starts N containers: a fixed name or a host port would collide.
    check("container_name" not in service, f"{name}: no container_name")
worker = services["worker"]
master = services["master"]
check("ports" not in worker, "worker: no host ports")
check("tcp://master:5555" in " ".join(worker["command"]), "worker connects to master:5555")
check(f"--log-format={log_format}" in worker["command"], f"worker: --log-format={log_format}")

named = set((config.get("volumes") or {}).keys())
mounts = [v.split(":") for v in master.get("volumes", []) if isinstance(v, str)]
check(any(m[0] in named and m[1] == "/data" for m in mounts), "master: a named volume at /data")

grace = re.fullmatch(r"(?:(\d+)m)?(?:(\d+)s)?", master.get("stop_grace_period", ""))
seconds = int(grace.group(1) or 0) * 60 + int(grace.group(2) or 0) if grace else 0
check(seconds >= 30, f"master: stop_grace_period >= 30 s (is {seconds} s)")
check(master.get("restart") == "on-failure", "master: restarted on a crash only")

# The command as the container runs it: compose writes a literal $ as $$.
environment = {k: str(v) for k, v in master.get("environment", {}).items()}
command = [a.replace("$$", "$") for a in master["command"]]
check(command[:2] == ["sh", "-c"] and "exec longjump-master " in command[2],
      "master: sh -c '... exec longjump-master ...'")
script = command[2].replace("exec longjump-master ", "printf '%s\\n' ", 1)
argv = subprocess.run(["sh", "-c", script], env=environment, check=True,
                      capture_output=True, text=True).stdout.split("\n")[:-1]
# The preset: the one given; with a problem alone, none (the master takes the problem's own).
expected = ["--preset", preset] if preset else [] if problem else ["--preset", "quick"]
for flag, value in (("--problem", problem), ("--generations", generations), ("--seed", seed)):
    if value:
        expected += [flag, value]
expected += ["--resume-if-present", "--local-workers", "0", "--bind", "tcp://0.0.0.0:5555",
             "--curve-secret-key", "/curve/master/secret.key",
             "--curve-authorized", "/curve/master/authorized",
             "--metrics", "0.0.0.0:9555", "--log-format", log_format]
check(argv == expected, f"master argv {argv}, expected {expected}")
metrics_port = argv[argv.index("--metrics") + 1].rsplit(":", 1)[1] if "--metrics" in argv else ""
check(metrics_port in [str(p) for p in master.get("expose", [])],
      f"master: the metrics port {metrics_port} exposed")

# CURVE: the keys service writes both volumes; each side mounts its own only, read-only, and its
# key flags point into it; nobody runs --insecure; master and workers wait for the keys.
keys = services["keys"]


def mounts_of(service):
    return {v.split(":")[0]: v.split(":")[1:] for v in service.get("volumes", [])
            if isinstance(v, str)}


def waits_for_keys(service):
    condition = (service.get("depends_on") or {}).get("keys", {}).get("condition")
    return condition == "service_completed_successfully"


check(mounts_of(keys).keys() >= {"curve-master", "curve-worker"} and
      {"curve-master", "curve-worker"} <= named, "keys: both curve volumes, named")
script = keys["command"][2]
for step in ("keygen /curve/master", "keygen /curve/worker",
             "/curve/worker/public.key /curve/master/authorized/",
             "/curve/master/public.key /curve/worker/server.key"):
    check(step in script, f"keys: the step '{step}'")
check(mounts_of(master).get("curve-master", [""])[0] == "/curve/master"
      and "ro" in mounts_of(master)["curve-master"] and "curve-worker" not in mounts_of(master),
      "master: curve-master (only) at /curve/master, read-only")
check(mounts_of(worker).get("curve-worker", [""])[0] == "/curve/worker"
      and "ro" in mounts_of(worker)["curve-worker"] and "curve-master" not in mounts_of(worker),
      "worker: curve-worker (only) at /curve/worker, read-only")
check({"--curve-server-key=/curve/worker/server.key",
       "--curve-secret-key=/curve/worker/secret.key"} <= set(worker["command"]),
      "worker: its CURVE keys from /curve/worker")
check(waits_for_keys(master) and waits_for_keys(worker), "master and worker wait for keys")
check(all("--insecure" not in " ".join(s.get("command", [])) for s in services.values()),
      "no --insecure")

for e in errors:
    print("docker-compose.yml: expected " + e, file=sys.stderr)
sys.exit(1 if errors else 0)
