#!/usr/bin/env bash
# Install the build and test dependencies from Debian 12's packages (with sudo when not root).
# qtbase5-dev: QString/QVariant for the PFC adapter's compile check (contactmodel/pfc/);
# g++-mingw-w64-x86-64: the Windows DLL cross build (scripts/build-windows-dll.sh);
# pybind11-dev, python3-dev, python3-numpy, python3-pytest: the Python module (python/) for /usr/bin/python3.
set -euo pipefail
if [ "$(id -u)" = "0" ]; then SUDO=""; else SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  g++ cmake make libeigen3-dev catch2 libfmt-dev nlohmann-json3-dev libcli11-dev libbenchmark-dev \
  python3 python3-matplotlib clang libclang-rt-14-dev \
  qtbase5-dev g++-mingw-w64-x86-64 liblammps-dev lammps python3-lammps openmpi-bin \
  pybind11-dev python3-dev python3-numpy python3-pytest >/dev/null
