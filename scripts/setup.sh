#!/usr/bin/env bash
# Idempotent set-up for snakesim on Debian 12: installs the compiler, CMake,
# the libraries snakesim builds against, and (for the HTML report front end)
# Node.js with the npm packages listed in report/package.json.
# Safe to run again: it installs only what is missing.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

APT_PACKAGES=(
  libeigen3-dev libyaml-cpp-dev libcli11-dev libfmt-dev
  libgtest-dev libbenchmark-dev libmujoco-dev nlohmann-json3-dev chromium libsundials-dev
  ca-certificates
  # studies: NLopt optimisers, MPI across machines
  libnlopt-cxx-dev libopenmpi-dev openmpi-bin
  # fuzzing and sanitizers (libFuzzer, ASan/UBSan runtimes)
  clang-14 libclang-rt-14-dev
  # Python module and its tests and examples (Debian's /usr/bin/python3); statsmodels: the
  # independent ANOVA the Taguchi test compares with (python/tests/test_taguchi_anova.py)
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-statsmodels
  ccache
)

missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Tools are checked by command, not package: a machine may carry Node.js from
# another Debian-format source whose package already provides npm.
command -v g++ >/dev/null || missing+=(g++)
command -v make >/dev/null || missing+=(make)
command -v cmake >/dev/null || missing+=(cmake)
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)
if [ "${#missing[@]}" -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# Versions: fail loudly, with the reason, when a tool is too old (a machine may
# carry an older tool from another source; apt does not replace it).
too_old=()
version_ge() {  # version_ge HAVE NEED: true when HAVE >= NEED (dotted numbers)
  [ "$(printf '%s\n%s\n' "$2" "$1" | sort -V | head -n1)" = "$2" ]
}
cmake_v="$(cmake --version 2>/dev/null | sed -n 's/^cmake version \([0-9.]*\).*/\1/p')"
version_ge "${cmake_v:-0}" 3.25 ||
  too_old+=("cmake ${cmake_v:-?} at $(command -v cmake) is older than 3.25 (CMakeLists.txt: cmake_minimum_required; Debian 12 has 3.25.1)")
gxx_v="$(g++ -dumpfullversion 2>/dev/null || g++ -dumpversion 2>/dev/null || true)"
version_ge "${gxx_v:-0}" 12 ||
  too_old+=("g++ ${gxx_v:-?} at $(command -v g++) is older than 12 (C++20; Debian 12 has g++ 12.2)")
# The Node.js minimum is report/package.json's engines field (playwright-core and esbuild accept it).
node_min="$(sed -n 's/.*"node": *">= *\([0-9][0-9]*\).*/\1/p' "$here/report/package.json" 2>/dev/null | head -n1)"
node_v="$(node --version 2>/dev/null | sed 's/^v//')"
if [ -n "$node_min" ] && ! version_ge "${node_v:-0}" "$node_min"; then
  too_old+=("Node.js ${node_v:-?} at $(command -v node) is older than ${node_min} (report/package.json engines; Debian 12 has 18.x)")
fi
if [ "${#too_old[@]}" -gt 0 ]; then
  for m in "${too_old[@]}"; do echo "setup: error: $m" >&2; done
  echo "setup: error: install a newer version first (or put one first on PATH) and run again" >&2
  exit 1
fi

# Front-end dependencies of the report, from the npm registry (lock file pinned).
if [ -f "$here/report/package.json" ]; then
  stamp="$here/report/node_modules/.snakesim-stamp"
  if [ ! -f "$stamp" ] || [ "$here/report/package-lock.json" -nt "$stamp" ] || [ "$here/report/package.json" -nt "$stamp" ]; then
    echo "setup: installing report front-end packages (npm ci)"
    (cd "$here/report" && npm ci --no-audit --no-fund --loglevel=error)
    touch "$stamp"
  fi
fi
