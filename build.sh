#!/usr/bin/env bash
# orbiflex — the one entry point.
#   ./build.sh         install dependencies, build the core and every FMU, run the demo
#   ./build.sh fmus    install dependencies, build the core and build/fmus/*.fmu
#   ./build.sh test    install dependencies, build everything, run the test suite
set -euo pipefail
cd "$(dirname "$0")"
mode="${1:-all}"
case "$mode" in all|fmus|test) ;; *) echo "usage: ./build.sh [fmus|test]" >&2; exit 2 ;; esac

DEBIAN_PACKAGES=(g++ cmake make libeigen3-dev nlohmann-json3-dev libsundials-dev python3-pip)

install_dependencies() {
  local missing=()
  for p in "${DEBIAN_PACKAGES[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
  if [ "${#missing[@]}" -gt 0 ]; then
    echo "== installing Debian packages: ${missing[*]}"
    local sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
  fi
  echo "== installing the Python package orbiflex and its dependencies"
  python3 -m pip install -q --disable-pip-version-check -e ".[test]"
}

build_core() {
  echo "== building the C++ core"
  local headers
  headers="$(python3 -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')"
  cmake -S fmu_src -B build/core -DCMAKE_BUILD_TYPE=Release -DFMI2_HEADERS="$headers" >/dev/null
  cmake --build build/core -j "$(nproc)" >/dev/null
}

build_fmus() {
  echo "== building FMUs"
  mkdir -p build/fmus
  for config in configs/*.yaml; do
    python3 -m orbiflex build "$config" -o "build/fmus/$(basename "${config%.yaml}").fmu"
  done
}

install_dependencies
build_core
build_fmus
case "$mode" in
  fmus) ;;
  all)
    echo "== main job: one orbit of ng_satellite (thesis §3.6, Fig. 3-8)"
    mkdir -p out
    python3 -m orbiflex simulate configs/ng_satellite.yaml --orbits 1 \
      --output out/ng_satellite.csv --plot out/ng_satellite.png
    ;;
  test)
    echo "== test suite"
    python3 -m pytest -q tests
    ;;
esac
