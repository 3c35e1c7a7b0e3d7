#!/usr/bin/env bash
# `docker-compose config` (Debian's docker-compose, v1) accepts docker/docker-compose.yml, and
# what it renders is what the README promises (check_compose.py), with and without variables.
set -euo pipefail
here=$(dirname "$0")
compose=$here/../../docker/docker-compose.yml
command -v docker-compose >/dev/null || { echo "docker-compose missing: deploy/install-deps.sh"; exit 1; }
env -u LONGJUMP_PRESET -u LONGJUMP_PROBLEM -u LONGJUMP_GENERATIONS -u LONGJUMP_SEED \
  -u LONGJUMP_LOG_FORMAT docker-compose -f "$compose" config |
  /usr/bin/python3 "$here/check_compose.py" "" "" "" "" ""
LONGJUMP_PRESET=zdt1 LONGJUMP_PROBLEM=zdt1 LONGJUMP_GENERATIONS=9 LONGJUMP_SEED=7 \
  LONGJUMP_LOG_FORMAT=json docker-compose -f "$compose" config |
  /usr/bin/python3 "$here/check_compose.py" zdt1 zdt1 9 7 json
env -u LONGJUMP_PRESET LONGJUMP_PROBLEM=zdt2 docker-compose -f "$compose" config |
  /usr/bin/python3 "$here/check_compose.py" "" zdt2 "" "" ""
echo "docker-compose.yml: ok"
