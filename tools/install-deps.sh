#!/usr/bin/env bash
# Installs what tandem needs to build, test and plot on Debian 12 (run as root). Idempotent:
# apt-get skips packages that are already installed.
set -euo pipefail
packages=(
  cmake g++ make
  libeigen3-dev libboost-dev libfcl-dev libccd-dev liboctomap-dev libdynamicedt3d-dev libassimp-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libcpp-httplib-dev libssl-dev
  coinor-libclp-dev pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libompl-dev libopencv-imgproc-dev
  python3 python3-matplotlib
  chromium libpng-dev clang libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
