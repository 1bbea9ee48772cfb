#!/usr/bin/env bash
# Installs the missing Debian packages listed in deps/debian-packages.txt, then configures and builds dkf.
# Usage: scripts/setup.sh [build-dir [target ...]]   (default: build, every target; BUILD_TYPE=Release;
# extra CMake options in DKF_CMAKE_ARGS, e.g. -DDKF_ARCH=x86-64-v3)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${1:-$root/build}"
shift || true
targets=("$@")
build_type="${BUILD_TYPE:-Release}"

install_missing() {
  local list="$1" missing=()
  while read -r pkg; do
    [[ -z "$pkg" || "$pkg" == \#* ]] && continue
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$pkg")
    fi
  done <"$list"
  if ((${#missing[@]})); then
    echo "dkf setup: installing ${missing[*]}"
    local sudo=""
    [[ $(id -u) -ne 0 ]] && sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

install_missing "$root/deps/debian-packages.txt"
# Ninja for a new build folder (an existing one keeps its generator: CMake cannot change it in place).
# Ninja starts a test's objects while the libraries it links are still compiling; Make waits for them.
generator=()
if [[ ! -f "$build_dir/CMakeCache.txt" ]] && command -v ninja >/dev/null; then
  generator=(-G Ninja)
fi
# shellcheck disable=SC2086  # DKF_CMAKE_ARGS is a list of options
cmake -S "$root" -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE="$build_type" ${DKF_CMAKE_ARGS:-} >/dev/null
if ((${#targets[@]})); then
  cmake --build "$build_dir" -j"$(nproc)" --target "${targets[@]}"
else
  cmake --build "$build_dir" -j"$(nproc)"
fi
