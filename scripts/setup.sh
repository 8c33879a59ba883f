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
  # Python module and its tests and examples (Debian's /usr/bin/python3)
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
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

# Front-end dependencies of the report, from the npm registry (lock file pinned).
if [ -f "$here/report/package.json" ]; then
  stamp="$here/report/node_modules/.snakesim-stamp"
  if [ ! -f "$stamp" ] || [ "$here/report/package-lock.json" -nt "$stamp" ] || [ "$here/report/package.json" -nt "$stamp" ]; then
    echo "setup: installing report front-end packages (npm ci)"
    (cd "$here/report" && npm ci --no-audit --no-fund --loglevel=error)
    touch "$stamp"
  fi
fi
