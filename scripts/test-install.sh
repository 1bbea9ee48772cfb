#!/usr/bin/env bash
# Checks that dkf installs and works as installed (docs/install.md), in a temporary folder:
#  1. CMake: builds the installed targets in BUILD_DIR (an existing tree is reused as configured),
#     `cmake --install` into a temporary prefix, builds tests/install_consumer against it
#     (find_package(dkf CONFIG), dkf::dkf) and runs it; the installed program's --version, `dkf ekf`
#     on the MEMS example (config/mems_0708.yaml, run from another folder: its data paths are
#     relative to the configuration file) and `dkf plot` on its results.
#  2. pip: a new virtual environment (--system-site-packages: Debian's NumPy and matplotlib), `pip
#     install --no-build-isolation --no-index` of the repository (offline, setuptools from Debian),
#     then the environment's dkf --version, `import dkf`, dkf ekf on the MEMS example and dkf plot.
#     The package is made from BUILD_DIR's module and program (setup.py, DKF_CMAKE_BUILD_DIR), so
#     nothing is compiled twice; DKF_PIP_OWN_BUILD=1 lets setup.py configure and build its own tree
#     (build-pip/, as a user's `pip install .` does).
# Every version printed must be CMakeLists.txt's project(dkf VERSION ...).
# Usage: scripts/test-install.sh [BUILD_DIR]   (default: build; extra CMake options in DKF_CMAKE_ARGS)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$(realpath -m "${1:-$root/build}")"
python=/usr/bin/python3  # Debian's, with NumPy and matplotlib
tmp="$(mktemp -d "${TMPDIR:-/tmp}/dkf-install.XXXXXX")"
trap 'echo "test-install: FAILED; its files are in $tmp" >&2' ERR
start=$SECONDS
step() { echo "test-install: [$((SECONDS - start)) s] $*"; }
fail() {
  echo "test-install: FAILED: $*" >&2
  exit 1
}
# Runs a command with its output in $tmp/<name>.log, shown when it fails.
logged() {
  local name="$1"
  shift
  if ! "$@" >"$tmp/$name.log" 2>&1; then
    tail -40 "$tmp/$name.log" >&2
    fail "$name: $* (log: $tmp/$name.log)"
  fi
}

version="$(sed -n 's/^project(dkf VERSION \([0-9][0-9.]*\).*/\1/p' "$root/CMakeLists.txt")"
[[ -n "$version" ]] || fail "no project(dkf VERSION ...) in CMakeLists.txt"
check_version() {  # what, printed version
  [[ "$2" == "$version" || "$2" == "dkf $version" ]] || fail "$1 printed '$2', expected $version"
  step "$1: $2"
}

# A run of the MEMS example and its figures with the given dkf, from $tmp (not the repository).
check_example() {  # name, dkf program
  local out="$tmp/$1"
  (cd "$tmp" && logged "$1-ekf" "$2" ekf -c "$root/config/mems_0708.yaml" -o "$out")
  "$python" - "$out/summary.json" <<'EOF' || fail "$1: $out/summary.json has no epochs"
import json, sys
s = json.load(open(sys.argv[1]))
sys.exit(0 if s["epochs"] > 10000 and s["gnss"]["used"] > 1000 else 1)
EOF
  (cd "$tmp" && logged "$1-plot" "$2" plot "$out")
  local png
  for png in trajectory position_error error_sigma attitude biases nis outage_errors; do
    [[ $(stat -c %s "$out/$png.png" 2>/dev/null || echo 0) -gt 20000 ]] || fail "$1: dkf plot wrote no $out/$png.png"
  done
  step "$1: dkf ekf and dkf plot on config/mems_0708.yaml ($out)"
}

# 1. CMake install and a project using it.
step "building dkf's installed targets in $build_dir"
logged build "$root/scripts/setup.sh" "$build_dir" dkf dkf_io
prefix="$tmp/prefix"
logged install cmake --install "$build_dir" --prefix "$prefix"
[[ -x "$prefix/bin/dkf" && -f "$prefix/share/dkf/plot_results.py" && -f "$prefix/include/dkf/filter/ekf.hpp" ]] ||
  fail "cmake --install left no bin/dkf, share/dkf/plot_results.py or include/dkf/filter/ekf.hpp in $prefix"
[[ ! -e "$prefix/include/dkf/cli" ]] || fail "the program's own headers (src/cli) were installed"
! grep -q "dkf_warnings\|dkf_python" "$prefix"/lib*/cmake/dkf/*.cmake ||
  fail "an internal target is part of the installed package configuration"
step "installed into $prefix"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
logged consumer-configure cmake -S "$root/tests/install_consumer" -B "$tmp/consumer" "${generator[@]}" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix"
logged consumer-build cmake --build "$tmp/consumer"
logged consumer-run "$tmp/consumer/consumer"
step "tests/install_consumer built against the prefix and passed"
check_version "installed dkf --version" "$("$prefix/bin/dkf" --version)"
check_example cmake-install "$prefix/bin/dkf"

# 2. pip install into a virtual environment.
venv="$tmp/venv"
logged venv "$python" -m venv --system-site-packages "$venv"
pip_env=(env -u DKF_CMAKE_BUILD_DIR)
[[ "${DKF_PIP_OWN_BUILD:-0}" == 1 ]] || pip_env=(env DKF_CMAKE_BUILD_DIR="$build_dir")
step "pip install --no-build-isolation $root (${pip_env[*]:1})"
logged pip "${pip_env[@]}" "$venv/bin/pip" install --no-build-isolation --no-index --no-cache-dir "$root"
check_version "pip-installed dkf --version" "$("$venv/bin/dkf" --version)"
check_version "dkf.__version__" "$(cd "$tmp" && "$venv/bin/python" -c 'import dkf; print(dkf.__version__)')"
check_version "the package's metadata" \
  "$(cd "$tmp" && "$venv/bin/python" -c 'import importlib.metadata as m; print(m.version("dkf"))')"
module="$(cd "$tmp" && "$venv/bin/python" -c 'import dkf; print(dkf.__file__)')"
[[ "$module" == "$venv"/lib/* ]] || fail "import dkf found $module, not the environment's"
check_example pip "$venv/bin/dkf"

trap - ERR
rm -rf "$tmp"
echo "test-install: all checks passed in $((SECONDS - start)) s"
