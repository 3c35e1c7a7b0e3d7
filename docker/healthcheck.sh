#!/usr/bin/env bash
# The image's HEALTHCHECK: healthy when the container's longjump process can do its work.
#   master: its --bind port accepts TCP connections, its --out directory is writable, and, if it
#           serves --metrics, GET /healthz answers 200: its event loop is not stuck (a stuck
#           master's ZeroMQ socket still accepts connections; master/metrics/board.hpp);
#   worker: the port of its --connect endpoint accepts TCP connections.
# Reads the process's own arguments from /proc, so it needs no flag or file of its own. bash's
# /dev/tcp opens the connection (the slim image has no netcat).
#   longjump-healthcheck [PID]
# PID: the process to probe (a host with several); by default the first longjump process found.
set -euo pipefail

# The value of flag $1 in the NUL-separated argument list of process $2.
arg() {
  local want=$1 pid=$2 previous="" a
  while IFS= read -r -d '' a; do
    [ "$previous" = "$want" ] && { printf '%s' "$a"; return 0; }
    [ "${a%%=*}" = "$want" ] && [ "$a" != "$want" ] && { printf '%s' "${a#*=}"; return 0; }
    previous=$a
  done <"/proc/$pid/cmdline"
  return 1
}

# Succeeds if tcp://HOST:PORT (HOST `*` or 0.0.0.0: this host) accepts a connection.
reachable() {
  local endpoint=${1#tcp://} host port
  host=${endpoint%:*}
  port=${endpoint##*:}
  case $host in '*' | 0.0.0.0) host=127.0.0.1 ;; esac
  timeout 3 bash -c "exec 3<>/dev/tcp/$host/$port" 2>/dev/null
}

# The HTTP status code GET $3 answers at HOST:PORT $1 (`*`, 0.0.0.0 and :: mean this host), with
# the body's last line on stdout after it.
http_get() {
  local host=${1#[} port=$2 path=$3 status line="" last=""
  host=${host%]}
  case $host in '*' | 0.0.0.0) host=127.0.0.1 ;; '::') host=::1 ;; esac
  exec 3<>"/dev/tcp/$host/$port" || return 1
  printf 'GET %s HTTP/1.0\r\nHost: healthcheck\r\n\r\n' "$path" >&3
  IFS=' ' read -r -t 3 _ status _ <&3 || { exec 3<&-; return 1; }
  while IFS= read -r -t 3 line <&3; do last=${line%$'\r'}; done
  exec 3<&-
  printf '%s %s' "$status" "$last"
}

# A container of one master and its local workers (the image's embedded example) is the master's:
# it is probed first, whatever the order of the PIDs.
procs=()
for comm in /proc/[0-9]*/comm; do
  [ "$(cat "$comm" 2>/dev/null)" = longjump-master ] && procs+=("$comm")
done
procs+=(/proc/[0-9]*/comm)
if [ $# -gt 0 ]; then
  [[ $1 =~ ^[0-9]+$ && -r /proc/$1/comm ]] || { echo "no process $1 (allowed: a PID)"; exit 1; }
  procs=("/proc/$1/comm")
fi
for comm in "${procs[@]}"; do
  pid=${comm#/proc/}
  pid=${pid%/comm}
  case $(cat "$comm" 2>/dev/null) in
    longjump-master)
      bind=$(arg --bind "$pid") || { echo "master without --bind: nothing to probe"; exit 0; }
      reachable "$bind" || { echo "master does not accept connections on $bind"; exit 1; }
      out=$(arg --out "$pid") || out=/data
      (cd /proc/"$pid"/cwd && [ -w "$out" ]) || { echo "master cannot write $out"; exit 1; }
      if metrics=$(arg --metrics "$pid"); then
        answer=$(http_get "${metrics%:*}" "${metrics##*:}" /healthz 2>/dev/null) || answer=""
        case $answer in
          "200 "*) ;;
          "") echo "master's metrics at $metrics do not answer"; exit 1 ;;
          *) echo "master unhealthy: /healthz at $metrics answers ${answer}"; exit 1 ;;
        esac
      fi
      exit 0
      ;;
    longjump-worke*)  # comm is cut at 15 characters
      connect=$(arg --connect "$pid") || exit 0  # `simulate` needs no master
      reachable "$connect" || { echo "worker cannot reach its master at $connect"; exit 1; }
      exit 0
      ;;
  esac
done
echo "no longjump-master or longjump-worker process"
exit 1
