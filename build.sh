#!/usr/bin/env bash
# TetFlow set-up and entry points, idempotent:
#   ./build.sh demo   install what is missing, build, install, render the demo scene to demo.png
#   ./build.sh test   install what is missing, build, install, run every test (ctest, in Xvfb), then
#                     the fuzz targets briefly and the whole suite under ASan+UBSan
#   ./build.sh build  install what is missing, build and install only
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${TETFLOW_BUILD_DIR:-$here/build}"
prefix="${TETFLOW_PREFIX:-/usr/local}"
packages=(cmake ninja-build g++ clang libclang-rt-14-dev pkg-config libvtk9-dev python3-vtk9 python3-numpy python3-matplotlib python3-scipy
  libcgal-dev libtet1.5-dev tetgen libopenexr-dev openexr xvfb xauth openmpi-bin libopenmpi-dev python3-mpi4py
  paraview paraview-dev qtbase5-dev qttools5-dev libqt5svg5-dev libqt5x11extras5-dev qtxmlpatterns5-dev-tools
  libqt5opengl5-dev)

as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

install_packages() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ "${#missing[@]}" -gt 0 ]; then
    echo "build.sh: installing ${missing[*]}"
    as_root apt-get update -qq
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

# python3-paraview cannot be installed beside python3-vtk9 (both own
# dist-packages/vtkmodules): unpack it privately, for the plugin's build
# (ParaView's module hierarchies) and for pvbatch/pvpython.
fetch_paraview_python() {
  local root="$build/paraview-python"
  [ -d "$root/usr/lib/python3/dist-packages/paraview" ] && return
  local version
  version="$(dpkg-query -W -f='${Version}' paraview)"
  mkdir -p "$build/debs"
  (cd "$build/debs" && rm -f python3-paraview_*.deb && apt-get download -qq "python3-paraview=$version")
  rm -rf "$root.part"
  dpkg-deb -x "$build/debs"/python3-paraview_*.deb "$root.part"
  mv "$root.part" "$root"
}

# The ParaView plugin: the same modules built against ParaView's VTK.
build_plugin() {
  fetch_paraview_python
  if [ ! -f "$build/paraview/build.ninja" ]; then
    cmake -S "$here" -B "$build/paraview" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
      -DTETFLOW_PARAVIEW_PLUGIN=ON -DTETFLOW_PARAVIEW_PYTHON_ROOT="$build/paraview-python" -DBUILD_TESTING=OFF
  fi
  cmake --build "$build/paraview" -j "$(nproc)"
  as_root cmake --install "$build/paraview" > /dev/null
}

build_and_install() {
  mkdir -p "$build"
  build_plugin
  if [ ! -f "$build/build.ninja" ]; then
    cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
      -DTETFLOW_DATA_DIR="${TETFLOW_DATA:-$here/../shared/data}"
  fi
  cmake --build "$build" -j "$(nproc)"
  as_root cmake --install "$build" > /dev/null
  as_root ldconfig
}

# The whole test suite again, built with AddressSanitizer and
# UndefinedBehaviorSanitizer (the ParaView plugin's test needs the plugin's
# own build and runs in the main suite only).
sanitizer_tests() {
  if [ ! -f "$build/sanitize/build.ninja" ]; then
    cmake -S "$here" -B "$build/sanitize" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTETFLOW_SANITIZE=ON \
      -DTETFLOW_DATA_DIR="${TETFLOW_DATA:-$here/../shared/data}"
  fi
  cmake --build "$build/sanitize" -j "$(nproc)"
  (cd "$build/sanitize" && xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" \
    ctest --output-on-failure -j 2 --timeout 2400 -E "ParaViewPlugin")
}

# The libFuzzer targets (clang), each run briefly on a copy of its corpus.
fuzz_tests() {
  if [ ! -f "$build/fuzz/build.ninja" ]; then
    CC=clang CXX=clang++ cmake -S "$here" -B "$build/fuzz" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTETFLOW_FUZZ=ON
  fi
  cmake --build "$build/fuzz" -j "$(nproc)"
  (cd "$build/fuzz" && ctest --output-on-failure -j 3)
}

cmd="${1:-demo}"
case "$cmd" in
  build) install_packages; build_and_install ;;
  demo) install_packages; build_and_install; tetflow render demo -o "${2:-demo.png}"; echo "wrote ${2:-demo.png}" ;;
  test)
    install_packages; build_and_install
    (cd "$build" && xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" ctest --output-on-failure -j 2 --timeout 1200)
    fuzz_tests
    sanitizer_tests ;;
  *) echo "usage: ./build.sh demo|test|build" >&2; exit 2 ;;
esac
