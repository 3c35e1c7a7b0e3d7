"""docker/docker-compose.yml run without a Docker engine, as local processes.
   run_compose_local.py BIN_DIR
Renders the compose file with Debian's `docker-compose config` (LONGJUMP_PRESET=zdt1, a short
run), takes each service's command, environment, volumes, restart policy and stop signal from the
rendered YAML and runs them as compose would: `keys` to completion, then the master, then 3
workers. The only changes are the container's paths and host names: each named volume's mount
point is a directory of a temporary dir (the image's WORKDIR, /data, is the `results` volume),
`longjump-*` are BIN_DIR's, and a service name in an endpoint (`tcp://master:5555`) is 127.0.0.1.
The processes get a network namespace of their own (`unshare --net`, as a container has), so
the compose file's fixed ports are theirs.
Mid-run (a checkpoint written, the workers paused so the run cannot end first) the master is
killed with SIGKILL; its restart policy (`on-failure`) starts it again with the same command,
it resumes from its checkpoint, and the final archive.csv must be byte-identical to that of an
undisturbed embedded run of the same preset, generations and seed.
Exit 77 (skipped) where no network namespace can be made."""
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import yaml

PRESET, GENERATIONS, SEED = "zdt1", "100", "7"
KILL_AFTER_GENERATION = 10
WORKERS = 3
here = os.path.dirname(os.path.abspath(__file__))
root = os.path.normpath(os.path.join(here, "..", ".."))
bin_dir = os.path.abspath(sys.argv[1])


def fail(message, logs=()):
    print(f"compose locally: {message}", file=sys.stderr)
    for path in logs:
        if os.path.exists(path):
            print(f"== {path}", file=sys.stderr)
            with open(path, encoding="utf-8", errors="replace") as f:
                print("".join(f.readlines()[-20:]), file=sys.stderr)
    sys.exit(1)


# A network namespace of our own, with only loopback up: ports 5555 and 9555 are ours alone.
if os.environ.get("LONGJUMP_COMPOSE_NETNS") != "1":
    env = dict(os.environ, LONGJUMP_COMPOSE_NETNS="1")
    argv = [sys.executable, os.path.abspath(__file__)] + sys.argv[1:]
    for unshare in (["unshare", "--net"], ["unshare", "--map-root-user", "--net"]):
        if subprocess.run(unshare + ["true"], capture_output=True).returncode == 0:
            os.execvpe(unshare[0], unshare + ["--"] + argv, env)
    print("compose locally: SKIPPED: `unshare --net` is refused here (no CAP_SYS_ADMIN, no user "
          "namespaces), and the compose file's fixed ports need a network namespace of their own")
    sys.exit(77)


def loopback_up():
    import fcntl
    import socket
    import struct
    siocgifflags, siocsifflags, iff_up = 0x8913, 0x8914, 0x1
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        flags = struct.unpack("16sh", fcntl.ioctl(s, siocgifflags, struct.pack("16sh", b"lo", 0)))[1]
        fcntl.ioctl(s, siocsifflags, struct.pack("16sh", b"lo", flags | iff_up))


loopback_up()

# The compose file rendered as `docker compose up` would see it with these variables.
render_env = {k: v for k, v in os.environ.items() if not k.startswith("LONGJUMP_")}
render_env.update(LONGJUMP_PRESET=PRESET, LONGJUMP_GENERATIONS=GENERATIONS, LONGJUMP_SEED=SEED)
compose_file = os.path.join(root, "docker", "docker-compose.yml")
rendered = subprocess.run(["docker-compose", "-f", compose_file, "config"], env=render_env,
                          check=True, capture_output=True, text=True).stdout
config = yaml.safe_load(rendered)
services = config["services"]
named_volumes = set((config.get("volumes") or {}).keys())

# The image's working directory (the compose file sets none; a service's working_dir would win).
with open(os.path.join(root, "docker", "Dockerfile"), encoding="utf-8") as f:
    image_workdir = re.findall(r"^WORKDIR\s+(\S+)", f.read(), re.M)[-1]

tmp = tempfile.mkdtemp(prefix="longjump-compose-")
processes = []  # every process started, for the cleanup


def cleanup():
    for p in processes:
        if p.poll() is None:
            p.kill()
            p.wait()
    shutil.rmtree(tmp, ignore_errors=True)


def volume_dir(name):
    path = os.path.join(tmp, "volume-" + name)
    os.makedirs(path, exist_ok=True)
    return path


def path_map(service):
    """Container path -> host path for each named volume the service mounts."""
    mapping = {}
    for v in service.get("volumes", []):
        source, target = (v.split(":")[:2] if isinstance(v, str)
                          else (v.get("source"), v.get("target")))
        if source not in named_volumes:
            fail(f"volume {v}: not a named volume; only those are mapped")
        mapping[target] = volume_dir(source)
    return mapping


def to_host(text, mapping):
    """Rewrites container paths (longest mount point first) and service host names."""
    for target in sorted(mapping, key=len, reverse=True):
        text = re.sub(re.escape(target) + r"(?=/|$|[^\w.-])", mapping[target], text)
    return re.sub(r"tcp://(" + "|".join(map(re.escape, services)) + r"):", "tcp://127.0.0.1:",
                  text)


class Service:
    """One container of a service: its command, environment and working directory on the host,
    its restart policy and stop signal from the rendered config."""

    def __init__(self, name, index=1):
        spec = services[name]
        self.name, self.log = name, os.path.join(tmp, f"{name}-{index}.log")
        mapping = path_map(spec)
        # Compose writes a literal $ as $$; the container gets a single one.
        self.argv = [to_host(str(a).replace("$$", "$"), mapping) for a in spec["command"]]
        workdir = spec.get("working_dir", image_workdir)
        self.cwd = to_host(workdir, mapping)
        if self.cwd == workdir:  # on no volume: in the container's own filesystem
            self.cwd = os.path.join(tmp, f"{name}-{index}-rootfs" + workdir)
        os.makedirs(self.cwd, exist_ok=True)
        self.env = {"PATH": f"{bin_dir}:/usr/bin:/bin", "HOME": self.cwd}
        self.env.update({k: str(v) for k, v in (spec.get("environment") or {}).items()})
        self.restart = str(spec.get("restart", "no"))
        self.stop_signal = getattr(signal, spec.get("stop_signal", "SIGTERM"))
        self.process, self.runs, self.stopped, self.last_exit = None, 0, False, None

    def start(self):
        with open(self.log, "a", encoding="utf-8") as log:
            log.write(f"--- start {self.runs + 1}: {self.argv}\n")
            log.flush()
            self.process = subprocess.Popen(self.argv, cwd=self.cwd, env=self.env, stdout=log,
                                            stderr=subprocess.STDOUT)
        processes.append(self.process)
        self.runs += 1

    def supervise(self):
        """Applies the restart policy to an exited container; True while it runs or will."""
        code = self.process.poll()
        if code is None:
            return True
        self.last_exit = code
        restart = (not self.stopped and (self.restart in ("always", "unless-stopped")
                                         or (self.restart == "on-failure" and code != 0)))
        if restart:
            time.sleep(0.1)  # docker's first restart delay
            self.start()
        return restart

    def stop(self):
        self.stopped = True
        if self.process.poll() is None:
            self.process.send_signal(self.stop_signal)
        self.process.wait(timeout=60)

    def signal(self, sig):
        if self.process.poll() is None:
            self.process.send_signal(sig)


def wait_until(what, condition, seconds, supervised):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        for s in supervised:
            s.supervise()
        if condition():
            return
        time.sleep(0.05)
    fail(f"timed out waiting for {what}", [s.log for s in supervised])


try:
    # depends_on: master and workers wait for `keys` to complete successfully.
    for name in ("master", "worker"):
        condition = (services[name].get("depends_on") or {}).get("keys", {}).get("condition")
        if condition != "service_completed_successfully":
            fail(f"{name} does not wait for keys (depends_on: {services[name].get('depends_on')})")
    keys = Service("keys")
    keys.start()
    if keys.process.wait(timeout=60) != 0:
        fail("the keys service failed", [keys.log])

    master = Service("master")
    workers = [Service("worker", i + 1) for i in range(WORKERS)]
    run_dir = os.path.join(master.cwd, "results", f"{PRESET}-seed{SEED}")
    checkpoints = os.path.join(run_dir, "checkpoints")
    everyone = [master] + workers
    master.start()
    for w in workers:
        w.start()

    def checkpointed(generation):
        names = os.listdir(checkpoints) if os.path.isdir(checkpoints) else []
        return any(int(n[4:10]) >= generation for n in names if re.fullmatch(r"gen-\d{6}\.ckpt", n))

    def checkpointed_while_running(generation):
        if master.runs > 1 or master.process.poll() is not None:
            fail(f"the master ended (exit {master.process.returncode}) before it wrote a "
                 f"checkpoint of generation {generation} in {checkpoints}", [master.log])
        return checkpointed(generation)

    wait_until(f"a checkpoint of generation {KILL_AFTER_GENERATION}",
               lambda: checkpointed_while_running(KILL_AFTER_GENERATION), 60, everyone)
    # Paused workers hold the run mid-generation, so that the kill cannot come after its end.
    for w in workers:
        w.signal(signal.SIGSTOP)
    master.signal(signal.SIGKILL)
    master.process.wait()
    for w in workers:
        w.signal(signal.SIGCONT)
    with open(master.log, encoding="utf-8") as f:
        if "done: " in f.read():
            fail("the run ended before the master was killed", [master.log])
    if master.process.returncode != -signal.SIGKILL:
        fail(f"the master exited {master.process.returncode} instead of being killed", [master.log])

    # The restart policy brings the master back; it must end the run (exit 0: not restarted).
    def restarted_and_finished():
        running = master.supervise()
        if master.runs < 2:
            fail(f"restart policy '{master.restart}' did not start the killed master again")
        if master.runs > 2:
            fail(f"the restarted master exited {master.last_exit} and was restarted "
                 f"again (restart policy '{master.restart}')", [master.log])
        return not running

    wait_until("the restarted master to finish", restarted_and_finished, 120, everyone)
    if master.process.returncode != 0:
        fail(f"the restarted master exited {master.process.returncode}", [master.log])
    # The run is over: its Shutdown ends every worker (exit 0) and their restart policy leaves
    # them down, so that `up` returns. (`unless-stopped` restarted them, to retry a master that
    # would not come back, until someone ran `down`.)
    wait_until("the workers to end with the run and stay down",
               lambda: all(w.process.poll() is not None for w in workers), 60, workers)
    for w in workers:
        if w.last_exit != 0:
            fail(f"a worker exited {w.last_exit} at the end of the run", [w.log])

    with open(master.log, encoding="utf-8") as f:
        runs = f.read().split("--- start ")
    second = runs[-1]
    for expected in ("CURVE: this endpoint is encrypted; 1 worker keys are authorized",
                     "resuming from", f"done: {GENERATIONS} generations"):
        if expected not in second:
            fail(f"the restarted master did not log '{expected}'", [master.log])
    if "CURVE: let in a worker" not in second:
        fail("no worker was let in by key after the restart", [master.log])

    # The undisturbed run: the same preset, generations and seed, embedded, in one go.
    reference = os.path.join(tmp, "reference")
    subprocess.run([os.path.join(bin_dir, "longjump-master"), "--preset", PRESET,
                    "--generations", GENERATIONS, "--seed", SEED, "--local-workers", "2",
                    "--out", reference], check=True, capture_output=True)
    with open(os.path.join(run_dir, "archive.csv"), "rb") as a, \
         open(os.path.join(reference, "archive.csv"), "rb") as b:
        if a.read() != b.read():
            fail("archive.csv differs from the undisturbed run's", [master.log])
    print(f"compose locally: ok (keys, master killed after generation {KILL_AFTER_GENERATION} and "
          f"restarted, {WORKERS} workers; archive.csv identical to an undisturbed run)")
finally:
    cleanup()
