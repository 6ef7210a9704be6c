#!/usr/bin/env bash
# Installs, from Debian 12's archive only, exactly the packages handeye builds, tests and runs
# with. Idempotent: packages already present are not touched, and nothing runs apt when
# everything is there. Needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev         # geometry and the solver
  libceres-dev          # Levenberg-Marquardt baseline
  libopencv-dev         # circle detection, images
  libpcl-dev            # peach segmentation, solver peer in the benchmark
  libboost-dev          # Beast (HTTP) and Asio
  nlohmann-json3-dev    # problem/result documents
  libspdlog-dev         # daemon logging
  libsqlite3-dev        # daemon store
  catch2                # tests
  libbenchmark-dev      # bench/
  clang-format          # style check
  curl jq               # examples/*.sh (the API from the shell) and their test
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
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
