#!/usr/bin/env bash
# Installs the Debian packages takeoff needs to build, test and run.
# Idempotent and quick when everything is installed already: apt-get runs
# only when a package is missing. Run as root on Debian 12.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang
  libeigen3-dev libopencv-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libsqlite3-dev
  ffmpeg assimp-testmodels chromium xvfb
  python3-onnx python3-numpy opencv-doc
)

missing=()
# Node.js and npm fetch the learned detector's models and its reference
# (scripts/setup_models.sh); a Node.js already installed is kept.
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)

for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [[ $(id -u) -eq 0 ]] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The learned keypoint detector: fetched and converted once (docs/cue.md).
"$(dirname "$0")/setup_models.sh"
