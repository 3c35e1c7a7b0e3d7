#!/usr/bin/env bash
# Installs every build and test dependency of longjump from Debian 12 packages.
# Runs as root (CI, containers) or through sudo. Idempotent.
#   deploy/install-deps.sh               build, tests, and the tools that check the deploy files
#   deploy/install-deps.sh --build-only  what the build needs without its tests (docker/Dockerfile's builder)
#   deploy/install-deps.sh --bench       everything, and the benchmarks' peer (bench/liggghts/run.sh)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  protobuf-compiler libprotobuf-dev        # wire, config and checkpoint messages
  libzmq3-dev cppzmq-dev libsodium-dev     # transport; libsodium: BLAKE2b hashes, CURVE keys
  libspdlog-dev libfmt-dev                 # logging
  libcli11-dev                             # command line
  nlohmann-json3-dev                       # objectives.json, JSON logs
  libcpp-httplib-dev                       # --metrics: the HTTP server (a shared library in Debian)
  libeigen3-dev                            # the multibody solver
  libgtest-dev libgmock-dev libbenchmark-dev
)
# Tests only (not the image's builder, which builds no tests).
test_tools=(
  libxml2-dev                              # tests: parse the VTK files, landing.svg and report.html back
  libpng-dev                               # tests: read the report's screenshot back
  # Tests: render report.html in headless Chromium (its DOM after the script ran, a screenshot).
  # 24 packages, 122 MB to download, 414 MB installed; 43 s to install on the project's machine.
  chromium
  # The fuzz targets (tests/fuzz, the `fuzz` preset): libFuzzer comes with clang, in compiler-rt.
  clang libclang-rt-14-dev
  # tests/integration/test_partition.cpp: network namespaces and veth pairs (`ip netns`, `ip link`);
  # a clean Debian 12 image has no `ip`.
  iproute2
)
# tests/deploy: render docker/docker-compose.yml and deploy/k8s, lint and run deploy/slurm. About
# 13 MB to download. kubernetes-client only where no kubectl is on PATH: Debian's is 1.20, which
# would replace a newer one the user installed.
deploy_tools=(
  docker-compose python3-yaml              # `docker-compose config`; PyYAML reads it back
  shellcheck                               # the Slurm scripts and the image's healthcheck
  # A single-node Slurm 22.05 for deploy/slurm/longjump.sbatch (munge, slurmctld, slurmd, the
  # client commands): 9 packages, 4 MB to download, 13 MB installed. The test runs its own
  # daemons from a temporary slurm.conf; the packages' units need /etc/slurm/slurm.conf (none
  # is written), so only munge's own service starts, on /run/munge, which the test does not use.
  slurm-wlm
)
command -v kubectl >/dev/null || deploy_tools+=(kubernetes-client)  # `kubectl kustomize`
# bench/liggghts/run.sh only: LIGGGHTS 3.8, the DEM kernel's peer (it brings OpenMPI). Not in CI.
bench_tools=(liggghts)
case "${1:-}" in
  --build-only) ;;
  --bench) packages+=("${test_tools[@]}" "${deploy_tools[@]}" "${bench_tools[@]}") ;;
  *) packages+=("${test_tools[@]}" "${deploy_tools[@]}") ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
# Through env: sudo's env_reset would drop a DEBIAN_FRONTEND set in front of it.
$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
