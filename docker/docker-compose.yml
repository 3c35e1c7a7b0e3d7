# One workstation: a master that waits for remote workers, and workers that connect to it.
#   docker compose -f docker/docker-compose.yml up --scale worker=4
# Results land in ./results (mounted at /data/results).
services:
  master:
    build: {context: .., dockerfile: docker/Dockerfile}
    image: longjump:latest
    command: ["longjump-master", "--preset", "quick", "--local-workers", "0",
              "--bind", "tcp://0.0.0.0:5555", "--out", "/data/results/quick-seed1"]
    volumes: ["../results:/data/results"]
    stop_signal: SIGINT        # the master checkpoints and exits 0; `--resume` continues
    stop_grace_period: 30s
  worker:
    image: longjump:latest
    command: ["longjump-worker", "--connect", "tcp://master:5555", "--slots", "1"]
    depends_on: [master]
    restart: on-failure        # a worker rejoins after a crash; the master re-dispatches its tasks
    stop_signal: SIGTERM       # finishes the running evaluation, then exits
