#!/usr/bin/env bash
# Installs the Debian 12 packages that Lithoscan's build, tests and benchmarks need
# (DESIGN.md section 4). Idempotent: does nothing when every package is present.
#   scripts/install-deps.sh            build + tests + benchmarks
#   scripts/install-deps.sh --compare  also PCL and CGAL, for the comparison benchmarks
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config
  # core libraries
  libeigen3-dev libnanoflann-dev libopenmesh-dev libtbb-dev libserialport-dev
  nlohmann-json3-dev libcli11-dev libqhull-dev
  # desktop application
  qt6-base-dev qt6-tools-dev qt6-tools-dev-tools qt6-l10n-tools libqt6opengl6-dev
  libqt6sql6-sqlite libqt6sql6-psql libvtk9-dev libgl1-mesa-dri
  libxcb1-dev  # the viewport's native window (ui/viewport/viewport_surface.cpp)
  # the catalogue: glTF writing; a PostgreSQL server that the tests start and stop themselves
  libtinygltf-dev postgresql-15
  # libpq for the blobs in binary (core/catalogue/pg_binary.h)
  libpq-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth
  # an independent reader of the exported meshes (OBJ, STL, OFF, PLY, glTF) for the tests
  libassimp-dev
)
if [[ "${1:-}" == "--compare" ]]; then
  packages+=(libpcl-dev libcgal-dev)
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
