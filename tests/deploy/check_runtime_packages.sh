#!/usr/bin/env bash
# The runtime image installs exactly the Debian packages of the libraries the binaries link:
#   check_runtime_packages.sh DOCKERFILE BINARY...
# Each library a binary needs directly (readelf NEEDED), resolved to its file by ldd and to its
# package by dpkg -S, must be in the Dockerfile's RUNTIME_LIBRARIES, which must list no other
# package and be installed by it. (Libraries needed only by those libraries come with their
# packages' dependencies.)
set -euo pipefail
dockerfile=$1
shift

# The package that owns library file $1: merged /usr means ldd may name /lib/... for a file the
# package lists as /usr/lib/... (or the other way round).
owner() {
  local file=$1 alt
  case $file in /usr/*) alt=${file#/usr} ;; *) alt=/usr$file ;; esac
  { dpkg -S "$file" 2>/dev/null || dpkg -S "$alt" 2>/dev/null || dpkg -S "$(readlink -f "$file")" 2>/dev/null; } |
    head -n1 | cut -d: -f1
}

needed=()
for binary in "$@"; do
  while read -r soname; do
    path=$(ldd "$binary" | awk -v s="$soname" '$1 == s && $2 == "=>" {print $3}')
    [ -n "$path" ] || { echo "$binary: ldd does not resolve $soname"; exit 1; }
    package=$(owner "$path")
    [ -n "$package" ] || { echo "$binary: $path ($soname) is in no Debian package"; exit 1; }
    needed+=("$package")
  done < <(readelf -d "$binary" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
done
mapfile -t needed < <(printf '%s\n' "${needed[@]}" | sort -u)

line=$(grep -E '^ARG RUNTIME_LIBRARIES="[^"]*"$' "$dockerfile") ||
  { echo "$dockerfile: no ARG RUNTIME_LIBRARIES=\"...\" line"; exit 1; }
line=${line#*\"}
mapfile -t listed < <(tr ' ' '\n' <<<"${line%\"}" | sed '/^$/d' | sort -u)
# shellcheck disable=SC2016  # the Dockerfile's text, not an expansion
grep -Fq 'tini ${RUNTIME_LIBRARIES}' "$dockerfile" ||
  { echo "$dockerfile: no apt-get install of tini \${RUNTIME_LIBRARIES}"; exit 1; }

missing=$(comm -23 <(printf '%s\n' "${needed[@]}") <(printf '%s\n' "${listed[@]}") | xargs)
extra=$(comm -13 <(printf '%s\n' "${needed[@]}") <(printf '%s\n' "${listed[@]}") | xargs)
[ -z "$missing" ] || echo "$dockerfile: RUNTIME_LIBRARIES lacks $missing"
[ -z "$extra" ] || echo "$dockerfile: RUNTIME_LIBRARIES lists packages no binary needs: $extra"
[ -z "$missing$extra" ] || exit 1
echo "runtime packages: ok (${needed[*]})"
