#!/usr/bin/env bash
# Installs the Debian packages saferl builds with (and any named as arguments). Safe to run
# again: installs only what is missing.
set -euo pipefail

packages=(build-essential cmake ninja-build ccache libeigen3-dev libgtest-dev libgmock-dev
          libbenchmark-dev libcli11-dev libmujoco-dev
          libqhull-dev libyaml-cpp-dev gnuplot-nox
          libprotobuf-dev protobuf-compiler libboost-dev
          libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri ffmpeg
          libopenmpi-dev openmpi-bin openssh-client)  # libqhull-dev: the mujoco CMake package names its
          # include directory; openssh-client: mpirun looks for a remote launcher even on one machine

# extra package names may be given as arguments
packages+=("$@")

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
