#!/usr/bin/env bash
# Installs the Debian 12 packages bladepath needs (only the missing ones), then
# configures and builds into build/ (BUILD_DIR). Idempotent; quiet when
# nothing is missing and the build is up to date. BUILD_TARGETS (space
# separated) builds only those targets; CMAKE_EXTRA_ARGS adds configure flags;
# EXTRA_PACKAGES adds Debian packages to install.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
BUILD_TYPE="${BUILD_TYPE:-Release}"

PACKAGES=(build-essential cmake pkg-config coinor-libipopt-dev libceres-dev
  libeigen3-dev libsuitesparse-dev nlohmann-json3-dev libcli11-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox
  libyaml-dev)
# shellcheck disable=SC2206
PACKAGES+=(${EXTRA_PACKAGES:-})  # e.g. clang for the sanitizer and fuzz build

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq >/dev/null
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# With ccache as the compiler launcher, the objects that use the tests'
# precompiled header (BLADEPATH_PCH) are cached only with this sloppiness;
# ccache still hashes the header itself, and no source uses __DATE__/__TIME__.
export CCACHE_SLOPPINESS="${CCACHE_SLOPPINESS:+$CCACHE_SLOPPINESS,}pch_defines,time_macros"

if [[ "${SETUP_NO_BUILD:-0}" != 1 ]]; then
  log="$(mktemp)"
  # shellcheck disable=SC2086
  if ! { cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" \
           ${CMAKE_EXTRA_ARGS:-} &&
         cmake --build "$BUILD_DIR" -j"$(nproc)" \
           ${BUILD_TARGETS:+--target $BUILD_TARGETS}; } >"$log" 2>&1; then
    tail -n 60 "$log" >&2
    echo "setup: build failed (full log: $log)" >&2
    exit 1
  fi
  rm -f "$log"
fi
