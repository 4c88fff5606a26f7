#!/usr/bin/env bash
# Installs every Debian 12 package the build, the tests and the samples need. Idempotent:
# packages already present are not touched, and nothing is fetched when all are installed.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang libclang-rt-14-dev clang-format
  libeigen3-dev libopencv-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libpng-dev libjpeg-dev       # the core's PNG and JPEG codecs (sdk/src/codec)
  libcurl4-openssl-dev         # the VLM selector module only (modules/vlm); never the core
  libfcl-dev libccd-dev
  cyclonedds-dev cyclonedds-tools
  python3 python3-numpy python3-torch python3-matplotlib
  python3-pil                  # intentnav-serve decodes the VLM request's PNG / JPEG images
  python3-can python3-serial   # the CAN peer tests (python-can slcan over a pty)
  libtorch-dev
  libgtest-dev libgmock-dev libbenchmark-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
