#!/usr/bin/env bash
# Installs every Debian package the toolbox needs to build and test. Idempotent:
# packages already present are skipped, so a second run costs one dpkg query.
#   bash scripts/install_deps.sh            build + test dependencies
#   bash scripts/install_deps.sh --peers    also the reference tools (Octave control, SciPy,
#                                           CSDP, SDPA, DSDP, CVXOPT) used to regenerate
#                                           reference data and by the peer benchmarks
set -euo pipefail

build_pkgs=(
  build-essential cmake pkg-config ninja-build
  libeigen3-dev libsuitesparse-dev libnlopt-cxx-dev coinor-libipopt-dev
  liblapack-dev libblas-dev
  nlohmann-json3-dev libtomlplusplus-dev libcli11-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  python3-jsonschema
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest   # the Python module (FDI_PYTHON)
  libopenmpi-dev openmpi-bin   # MPI ranks for fdi select/thresholds/evaluate (FDI_MPI, docs/batch.md)
  clang-14 libclang-rt-14-dev  # the libFuzzer harnesses under ASan + UBSan that CI runs (FDI_FUZZ, scripts/fuzz.sh)
)
peer_pkgs=(
  octave octave-control python3-scipy python3-cvxopt
  coinor-csdp sdpa dsdp
  # bench/sdp/run.sh SDP_BLAS=openblas-serial|openblas-pthread. Note: their postinst makes OpenBLAS the
  # system libblas.so.3 / liblapack.so.3 (update-alternatives priority 100/90 over reference's 10).
  libopenblas0-serial libopenblas0-pthread
)

want=("${build_pkgs[@]}")
for arg in "$@"; do
  case "$arg" in
    --peers) want+=("${peer_pkgs[@]}") ;;
  esac
done

missing=()
for p in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  echo "install_deps: all ${#want[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
