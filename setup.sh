#!/usr/bin/env bash
# LigamentModeling setup: installs every Debian 12 package the project needs, configures and
# builds the plugin, then (optionally) runs the main job or the full test suite.
#
#   ./setup.sh          install + build
#   ./setup.sh demo     install + build + main job on the built-in demo data (writes ./output)
#   ./setup.sh test     install + build + the full CTest suite (C++ and Python tests)
#   ./setup.sh bench    install + build + every benchmark (writes Testing/Benchmarks/BENCHMARKS.md
#                       and plots/; about 15-20 min on 2 cores)
#
# Idempotent: packages already present are not reinstalled, the build is incremental.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${LIGAMENT_BUILD_DIR:-$here/build}"
jobs="$(nproc 2>/dev/null || echo 2)"
mode="${1:-build}"

# ParaView 5.11 with the -dev packages its CMake config asks for (Qt5, HDF5 openmpi, MPI,
# GDAL, FFMPEG, GLEW, ...), the algorithm libraries, test tools.
packages=(
  build-essential cmake git pkg-config
  paraview paraview-dev python3-paraview
  qtbase5-dev qtbase5-private-dev qttools5-dev qtxmlpatterns5-dev-tools libqt5svg5-dev
  libqt5x11extras5-dev
  libhdf5-openmpi-dev libopenmpi-dev openmpi-bin python3-mpi4py
  libgdal-dev libavcodec-dev libavformat-dev libavutil-dev libswscale-dev libswresample-dev
  libglew-dev libgl2ps-dev libnetcdf-dev libtheora-dev libtiff-dev libpng-dev libjpeg-dev
  liblz4-dev liblzma-dev libxml2-dev libexpat1-dev libfreetype-dev zlib1g-dev libboost-dev
  libutfcpp-dev libdouble-conversion-dev python3-dev libx11-dev libgl-dev libxt-dev
  libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev libtet1.5-dev liblbfgspp-dev
  libspectra-dev libnanoflann-dev nlohmann-json3-dev
  libgtest-dev googletest
  python3-numpy python3-matplotlib python3-pyqt5 xvfb xauth
  valgrind
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "[setup] installing ${#missing[@]} Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "[setup] error: installing packages needs root (run as root or with sudo)" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}"
else
  echo "[setup] all ${#packages[@]} Debian packages present"
fi

echo "[setup] configuring and building in $build"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >"$here/.setup-configure.log" 2>&1 || {
  cat "$here/.setup-configure.log" >&2; exit 1; }
cmake --build "$build" -j "$jobs"

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
case "$mode" in
  build) ;;
  demo)
    LIGAMENT_BUILD_DIR="$build" PYTHONPATH="$here/Python" \
      pvbatch "$here/Python/ligament_demo.py" --output "${LIGAMENT_OUTPUT:-$here/output}"
    ;;
  test)
    ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 900
    ;;
  bench)
    cmake --build "$build" --target benchmarks
    ;;
  *)
    echo "usage: $0 [build|demo|test|bench]" >&2
    exit 2
    ;;
esac
