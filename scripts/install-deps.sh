#!/usr/bin/env bash
# Installs the Debian 12 packages that building and testing trussplan need. When every one is
# already installed it does nothing, so it needs neither the network nor root on a ready machine.
set -euo pipefail

packages=(
  g++ cmake make pkg-config
  libeigen3-dev libsuitesparse-dev libboost-graph-dev
  nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev googletest libbenchmark-dev
  libcairo2-dev fonts-dejavu-core libexpat1-dev
  clang libclang-rt-14-dev
  libcpp-httplib-dev chromium
  dpkg-dev curl
  pybind11-dev python3-dev python3-pytest python3-numpy python3-pandas python3-matplotlib
)
# dpkg-dev: dpkg-shlibdeps, which cpack uses for the Debian package's dependencies; curl: the
# install test fetches the installed server's page. pybind11, python3-dev and the rest: the Python
# package (python/, docs/python.md), its tests and its worked study.
# node and npm build the viewer page (web/) and run the browser tests; any node 18 or later does,
# so Debian's are installed only when there is none.
if ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

if ! command -v dpkg >/dev/null 2>&1; then
  echo "install-deps: dpkg not found; install these packages by hand: ${packages[*]}" >&2
  exit 1
fi

missing=()
for package in "${packages[@]}"; do
  if ! dpkg -s "$package" 2>/dev/null | grep -q '^Status: install ok installed'; then
    missing+=("$package")
  fi
done
if [ "${#missing[@]}" -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=()
if [ "$(id -u)" -ne 0 ]; then
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update
"${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
