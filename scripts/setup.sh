#!/usr/bin/env bash
# Installs every Debian bookworm package acsmesh needs to build, test and run.
# Idempotent: when everything is present it only runs dpkg-query and exits (well under a second).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  clang-14 libclang-rt-14-dev
  libeigen3-dev libopenmesh-dev libdraco-dev draco
  libgtest-dev libgmock-dev libbenchmark-dev
  libtbb-dev libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libpng-dev
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc
  python3-grpcio python3-protobuf python3-numpy openssl libssl-dev
)
# Test tools (not needed to build; ACSMESH_SETUP=build skips them, as docker/Dockerfile does):
# nginx for the loopback affinity test, python3-yaml for the manifest and compose checks, and
# kubectl for `kubectl kustomize`. Debian's kubernetes-client owns /usr/bin/kubectl, so it is
# only installed where no kubectl exists (another package's kubectl would conflict with it).
if [ "${ACSMESH_SETUP:-all}" != "build" ]; then
  packages+=(nginx-light python3-yaml)
  if ! command -v kubectl >/dev/null; then packages+=(kubernetes-client); fi
fi

# CGAL for the side-by-side benchmark only (bench/cgal, -DACSMESH_BUILD_CGAL_BENCH=ON):
# ACSMESH_WITH_CGAL=1 adds it; nothing else needs it.
if [ "${ACSMESH_WITH_CGAL:-0}" = "1" ]; then packages+=(libcgal-dev); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
