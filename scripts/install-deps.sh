#!/usr/bin/env bash
# Installs the Debian packages curious needs, only those that are missing.
# Idempotent: a second run installs nothing. Uses sudo only when not root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config clang-format
  libmujoco-dev libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev
  libosmesa6-dev libpng-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  python3-matplotlib python3-numpy
  parallel  # GNU parallel runs the manifests of scripts/*_study.sh
  libyaml-cpp-dev  # spec files (docs/spec-format.md)
  libtinyxml2-dev  # robot descriptions edited in memory (fixed root, scene additions)
  libmujoco-samples  # MuJoCo's own models, among them the humanoid of experiments/
  pybind11-dev python3-pybind11 python3-dev  # the Python package (docs/python.md)
  python3-pytest  # its tests, under /usr/bin/python3
  clang libfuzzer-14-dev  # scripts/fuzz.sh: the loaders' fuzz harnesses (fuzz/), not the normal build
  libglfw3-dev  # the live viewer (--view)
  xvfb xauth python3-xlib  # a display for the viewer's test, and its close button (tests/viewer)
  ffmpeg  # curious render --video encodes through a pipe; ffprobe checks it in the tests
  slurm-wlm  # a one-node Slurm cluster in the tests (tests/study, docs/slurm.md)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
