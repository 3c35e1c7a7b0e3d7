#!/usr/bin/env bash
# Installs every build and test dependency of longjump from Debian 12 packages.
# Runs as root (CI, containers) or through sudo. Idempotent.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  protobuf-compiler libprotobuf-dev        # wire, config and checkpoint messages
  libzmq3-dev cppzmq-dev libsodium-dev     # transport; libsodium: BLAKE2b hashes, CURVE keys
  libspdlog-dev libfmt-dev                 # logging
  libcli11-dev                             # command line
  nlohmann-json3-dev                       # objectives.json, JSON logs
  libeigen3-dev                            # the multibody solver
  libgtest-dev libgmock-dev libbenchmark-dev
  libxml2-dev                              # tests: parse the VTK files, landing.svg and report.html back
  libpng-dev                               # tests: read the report's screenshot back
  # Tests: render report.html in headless Chromium (its DOM after the script ran, a screenshot).
  # 24 packages, 122 MB to download, 414 MB installed; 43 s to install on the project's machine.
  chromium
)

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
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
