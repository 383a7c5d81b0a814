#!/usr/bin/env bash
# LigamentModeling setup: installs every Debian 12 package the project needs, configures and
# builds the plugin, then (optionally) runs the main job or the full test suite.
#
#   ./setup.sh          install + build
#   ./setup.sh demo     install + build + main job on the built-in demo data (writes ./output)
#   ./setup.sh test     install + build + the full CTest suite (C++ and Python tests, the
#                       bad-input catalogue), then the sanitizer build (build-asan/: the core
#                       library and its C++ tests under ASan+UBSan, the libFuzzer targets) and
#                       its tests: the C++ suite under the sanitizers and bounded fuzzing
#   ./setup.sh sanitizers   only the sanitizer build and the C++ suite under ASan+UBSan
#   ./setup.sh fuzz         only the sanitizer build and the bounded fuzzing
#   ./setup.sh bench    install + build + every benchmark (writes Testing/Benchmarks/BENCHMARKS.md
#                       and plots/; about 15-20 min on 2 cores)
#
# Idempotent: packages already present are not reinstalled, the build is incremental.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${LIGAMENT_BUILD_DIR:-$here/build}"
asan_build="${LIGAMENT_SANITIZER_BUILD_DIR:-$here/build-asan}"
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
  clang libclang-rt-14-dev
  python3-numpy python3-matplotlib python3-pyqt5 xvfb xauth
  valgrind
  calculix-ccx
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

# The normal build (plugin + tests).
build_main() {
  echo "[setup] configuring and building in $build"
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >"$here/.setup-configure.log" 2>&1 || {
    cat "$here/.setup-configure.log" >&2; exit 1; }
  cmake --build "$build" -j "$jobs"
}

# The sanitizer build (docs/Robustness.md): clang, LigamentCore + LigamentCoreTests + the
# fuzz targets under ASan+UBSan, no ParaView plugin.
build_asan() {
  echo "[setup] configuring and building the sanitizer build (ASan+UBSan, libFuzzer) in $asan_build"
  local t0=$SECONDS
  CC=clang CXX=clang++ cmake -S "$here" -B "$asan_build" -DCMAKE_BUILD_TYPE=Release \
    -DLIGAMENT_ENABLE_FUZZING=ON >"$here/.setup-configure-asan.log" 2>&1 || {
    cat "$here/.setup-configure-asan.log" >&2; exit 1; }
  cmake --build "$asan_build" -j "$jobs"
  echo "[setup] sanitizer build took $((SECONDS - t0)) s"
}

# ctest on a build folder and a label filter; returns ctest's status, never exits.
run_ctest() {
  local dir="$1"; shift
  local t0=$SECONDS rc=0
  ctest --test-dir "$dir" --output-on-failure -j "$jobs" --timeout 900 "$@" || rc=$?
  echo "[setup] ctest ${*:-(all)} in $dir: $((SECONDS - t0)) s, status $rc"
  return "$rc"
}

# The counts the robustness tests print (catalogue cases, fuzz executions, sanitizer tests).
summary() {
  local log="$build/Testing/Temporary/LastTest.log" alog="$asan_build/Testing/Temporary/LastTest.log"
  echo "[setup] ---- robustness summary ----"
  if [ -f "$log" ]; then
    grep -h "^bad-input catalogue:" "$log" | sed 's/^/[setup] /' || true
  fi
  if [ -f "$alog" ]; then
    # the fuzz lines first: `ctest -N` below rewrites LastTest.log
    local n fuzz
    fuzz="$(grep -h "^fuzz fuzz_.*executions\|^fuzz fuzz_.*FAILED" "$alog" || true)"
    n="$(ctest --test-dir "$asan_build" -N -L sanitizers | sed -n 's/^Total Tests: //p')"
    echo "[setup] C++ tests under ASan+UBSan: ${n:-0} (LigamentCoreTests, $asan_build)"
    echo "[setup] fuzz targets: $(printf '%s' "$fuzz" | grep -c 'executions' || true)"
    [ -z "$fuzz" ] || printf '%s\n' "$fuzz" | sed 's/^/[setup]   /'
  fi
}

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
case "$mode" in
  build) build_main ;;
  demo)
    build_main
    LIGAMENT_BUILD_DIR="$build" PYTHONPATH="$here/Python" \
      pvbatch "$here/Python/ligament_demo.py" --output "${LIGAMENT_OUTPUT:-$here/output}"
    ;;
  test)
    build_main
    status=0
    run_ctest "$build" || status=1
    build_asan
    run_ctest "$asan_build" || status=1
    summary
    exit "$status"
    ;;
  sanitizers)
    build_asan
    status=0
    run_ctest "$asan_build" -L sanitizers || status=1
    summary
    exit "$status"
    ;;
  fuzz)
    build_asan
    status=0
    run_ctest "$asan_build" -L fuzz || status=1
    summary
    exit "$status"
    ;;
  bench)
    build_main
    cmake --build "$build" --target benchmarks
    ;;
  *)
    echo "usage: $0 [build|demo|test|bench|sanitizers|fuzz]" >&2
    exit 2
    ;;
esac
