# One machine: a master that waits for workers, and any number of workers that connect to it.
#   docker compose -f docker/docker-compose.yml up --build --scale worker=4
#   LONGJUMP_PRESET=zdt1 LONGJUMP_SEED=7 docker compose -f docker/docker-compose.yml up --scale worker=2
# Results and checkpoints go to the named volume `results`, in /data/results/<preset>-seed<S>.
# LONGJUMP_PRESET (default quick, or LONGJUMP_PROBLEM's own preset), LONGJUMP_PROBLEM,
# LONGJUMP_GENERATIONS and LONGJUMP_SEED (default:
# the preset's) choose the run, LONGJUMP_SLOTS the evaluations per worker (default 1),
# LONGJUMP_LOG_FORMAT the logs of both (text, the default, or json). The master serves Prometheus
# metrics at http://master:9555/metrics, to a Prometheus on the compose network. Stopping the
# master (`docker compose stop`, Ctrl-C) checkpoints it; `up` again continues the run
# (--resume-if-present), and so does a master restarted after a crash.
# CURVE (README "Security"): the one-shot service `keys` makes a key pair for the master and one
# for the workers on first `up` (kept in the volumes curve-master and curve-worker, so a later `up`
# reuses them), authorizes the workers' public key and hands the workers the master's. The master
# mounts only its own volume, the workers only theirs: neither holds the other's secret key.
services:
  keys:
    image: longjump:latest
    command:
      - sh
      - -c
      - >-
        set -e;
        test -e /curve/master/secret.key || longjump-master keygen /curve/master;
        test -e /curve/worker/secret.key || longjump-master keygen /curve/worker;
        mkdir -p /curve/master/authorized;
        cp /curve/worker/public.key /curve/master/authorized/compose-workers.key;
        cp /curve/master/public.key /curve/worker/server.key
    volumes: ["curve-master:/curve/master", "curve-worker:/curve/worker"]
    restart: "no"
  master:
    build: {context: .., dockerfile: docker/Dockerfile}
    image: longjump:latest
    # A flag always overrides the preset, so only the variables that are set become flags (a
    # shell's ${VAR:+...}: compose files have no such form). With neither LONGJUMP_PRESET nor
    # LONGJUMP_PROBLEM the preset is quick; with LONGJUMP_PROBLEM alone, the master takes that
    # problem's own preset. --out defaults to /data/results/<preset>-seed<S>, one run per preset
    # and seed.
    command:
      - sh
      - -c
      - >-
        preset=$$LONGJUMP_PRESET;
        [ -n "$$preset" ] || [ -n "$$LONGJUMP_PROBLEM" ] || preset=quick;
        exec longjump-master $${preset:+--preset "$$preset"}
        $${LONGJUMP_PROBLEM:+--problem "$$LONGJUMP_PROBLEM"}
        $${LONGJUMP_GENERATIONS:+--generations "$$LONGJUMP_GENERATIONS"}
        $${LONGJUMP_SEED:+--seed "$$LONGJUMP_SEED"}
        --resume-if-present --local-workers 0 --bind tcp://0.0.0.0:5555
        --curve-secret-key /curve/master/secret.key --curve-authorized /curve/master/authorized
        --metrics 0.0.0.0:9555 --log-format "$$LONGJUMP_LOG_FORMAT"
    depends_on:
      keys: {condition: service_completed_successfully}
    environment:
      LONGJUMP_PRESET: ${LONGJUMP_PRESET:-}
      LONGJUMP_PROBLEM: ${LONGJUMP_PROBLEM:-}
      LONGJUMP_GENERATIONS: ${LONGJUMP_GENERATIONS:-}
      LONGJUMP_SEED: ${LONGJUMP_SEED:-}
      LONGJUMP_LOG_FORMAT: ${LONGJUMP_LOG_FORMAT:-text}
    volumes: ["results:/data", "curve-master:/curve/master:ro"]
    # Within the compose network only: workers reach it as `master`, a Prometheus scrapes its
    # metrics port; nothing on the host.
    expose: ["5555", "9555"]
    stop_signal: SIGTERM
    # The master checkpoints in well under a second; the margin is for a slow volume.
    stop_grace_period: 60s
    # A crash (non-zero exit) restarts it, and it resumes; a finished or stopped run stays down.
    restart: on-failure
  worker:
    image: longjump:latest
    command:
      - longjump-worker
      - --connect=tcp://master:5555
      - --slots=${LONGJUMP_SLOTS:-1}
      - --curve-server-key=/curve/worker/server.key
      - --curve-secret-key=/curve/worker/secret.key
      - --log-format=${LONGJUMP_LOG_FORMAT:-text}
    volumes: ["curve-worker:/curve/worker:ro"]
    depends_on:
      master: {condition: service_started}
      keys: {condition: service_completed_successfully}
    # A worker that fails (a crash, an OOM kill) is restarted. The master's Shutdown ends it with
    # exit 0, at the end of the run and when the master checkpoints (`stop`; `up` starts them
    # all again), and it stays down, so that `up` returns when the run is done. A master that
    # crashed sends none: its workers wait for it to come back.
    restart: on-failure
    stop_signal: SIGTERM       # finishes the running evaluation, then exits
    stop_grace_period: 60s     # one long-jump evaluation takes about 12 s
volumes:
  results:
  curve-master:
  curve-worker:
