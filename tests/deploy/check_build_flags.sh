#!/usr/bin/env bash
# A build given a compiler flag that can change how doubles round (-march=native, -mfma, AVX-512,
# fast-math) is refused at configure time with a message naming the flag and its variable
# (cmake/portable_flags.cmake, docs/design.md §7), whether it comes from -DCMAKE_CXX_FLAGS or from
# the CXXFLAGS environment variable; the portable -march values and -mtune pass, and
# LONGJUMP_ALLOW_NONPORTABLE_FLAGS=ON lets a refused flag through. The expectation comes from
# outside the code under test: GCC 12 fused a multiply-add under AVX-512 and the disk-pair kernel's
# forces changed in their last bits (Dem.EveryDiskPairKernelGivesTheSameBits on such a build).
#   check_build_flags.sh CMAKE SOURCE_DIR
set -euo pipefail
cmake=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
configure() {  # configure NAME ARGS...: configures a fresh build tree; its output in $tmp/NAME.log
  local name=$1
  shift
  "$cmake" -S "$src" -B "$tmp/$name" -DLONGJUMP_BUILD_TESTS=OFF -DLONGJUMP_BUILD_BENCH=OFF "$@" \
    >"$tmp/$name.log" 2>&1
}
refused() {  # refused NAME FLAG VARIABLE ARGS...
  local name=$1 flag=$2 variable=$3
  shift 3
  if configure "$name" "$@"; then
    echo "FAIL: $name: configured with $flag"
    exit 1
  fi
  # CMake wraps the message: join its lines before matching.
  if ! tr -s ' \n' ' ' <"$tmp/$name.log" | grep -qF -- "$variable holds $flag, which can change how doubles round"; then
    echo "FAIL: $name: no message naming $variable and $flag"
    cat "$tmp/$name.log"
    exit 1
  fi
  echo "refused: $flag in $variable"
}
accepted() {  # accepted NAME ARGS...
  local name=$1
  shift
  if ! configure "$name" "$@"; then
    echo "FAIL: $name: refused ($*)"
    cat "$tmp/$name.log"
    exit 1
  fi
  echo "accepted: $*"
}
refused native -march=native CMAKE_CXX_FLAGS -DCMAKE_CXX_FLAGS="-O2 -march=native -g"
refused v3 -march=x86-64-v3 CMAKE_CXX_FLAGS_RELEASE -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O3 -march=x86-64-v3"
refused avx512 -mavx512f CMAKE_CXX_FLAGS -DCMAKE_CXX_FLAGS=-mavx512f
refused fast_math -ffast-math CMAKE_CXX_FLAGS -DCMAKE_CXX_FLAGS=-ffast-math
CXXFLAGS="-mfma" refused env_fma -mfma CMAKE_CXX_FLAGS
accepted portable -DCMAKE_CXX_FLAGS="-march=x86-64-v2 -mtune=native -O2"
accepted allowed -DCMAKE_CXX_FLAGS=-march=native -DLONGJUMP_ALLOW_NONPORTABLE_FLAGS=ON
echo "build flags: ok"
