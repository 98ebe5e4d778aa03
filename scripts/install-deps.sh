#!/usr/bin/env bash
# Installs every Debian 12 package heartcal needs to build and test. Idempotent;
# silent when everything is present. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git time
  libeigen3-dev
  libsuitesparse-dev libopenblas0-pthread libopenblas-pthread-dev
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libopencv-dev
  libvtk9-dev
  libnifti2-dev
  libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev
  libgtest-dev zlib1g-dev libexpat1-dev
  libnlopt-dev libnlopt-cxx-dev gnuplot-nox
  slurm-wlm munge
  gmsh   # the Arostica benchmark on the toolkit's kind of mesh (verify-arostica AROSTICA_GMSH=5)
  clang libclang-rt-14-dev   # libFuzzer (scripts/fuzz.sh)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "install-deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# CHOLMOD must run on OpenBLAS: the reference BLAS factorises about 10x slower.
blas=$(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3 2>/dev/null || true)
case "$blas" in
  *openblas*) ;;
  *)
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo update-alternatives --quiet --set libblas.so.3-x86_64-linux-gnu \
      /usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3
    $sudo update-alternatives --quiet --set liblapack.so.3-x86_64-linux-gnu \
      /usr/lib/x86_64-linux-gnu/openblas-pthread/liblapack.so.3
    ;;
esac
