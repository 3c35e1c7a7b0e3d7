#!/usr/bin/env bash
# The image's HEALTHCHECK: healthy when the container's longjump process can do its work.
#   master: its --bind port accepts TCP connections, and its --out directory is writable;
#   worker: the port of its --connect endpoint accepts TCP connections.
# Reads the process's own arguments from /proc, so it needs no flag or file of its own. bash's
# /dev/tcp opens the connection (the slim image has no netcat).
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

for comm in /proc/[0-9]*/comm; do
  pid=${comm#/proc/}
  pid=${pid%/comm}
  case $(cat "$comm" 2>/dev/null) in
    longjump-master)
      bind=$(arg --bind "$pid") || { echo "master without --bind: nothing to probe"; exit 0; }
      reachable "$bind" || { echo "master does not accept connections on $bind"; exit 1; }
      out=$(arg --out "$pid") || out=/data
      (cd /proc/"$pid"/cwd && [ -w "$out" ]) || { echo "master cannot write $out"; exit 1; }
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
