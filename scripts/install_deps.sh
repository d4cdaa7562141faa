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
  libopenblas0-serial          # the system BLAS/LAPACK of everything (pinned below; README.md, Two commands)
)
peer_pkgs=(
  octave octave-control python3-scipy python3-cvxopt
  coinor-csdp sdpa dsdp
  # bench/sdp/run.sh SDP_BLAS=openblas-pthread (the pin below keeps the system BLAS serial: the pthread
  # package's postinst would otherwise win on update-alternatives priority, 100 over serial's 90).
  libopenblas0-pthread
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
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
if ((${#missing[@]} == 0)); then
  echo "install_deps: all ${#want[@]} packages present"
else
  echo "install_deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The system libblas.so.3 / liblapack.so.3 (what the toolbox, Ipopt, MUMPS, Octave and the SDP peers load):
# Debian's single-threaded OpenBLAS. Serial, not pthread: CI and ctest run two jobs on two cores, and the
# dense kernels (solvers/src/dense_ma27.cpp) are called from one thread. Idempotent (one query when set).
# libopenblas.so.0 too: libblas.so.3 and liblapack.so.3 are loaded through /usr/lib/x86_64-linux-gnu, so
# their $ORIGIN RUNPATH finds the libopenblas.so.0 of that directory, the pthread build if it is installed.
triplet=$(gcc -print-multiarch 2>/dev/null || true)
triplet=${triplet:-x86_64-linux-gnu}
openblas=/usr/lib/$triplet/openblas-serial
for lib in libblas.so.3 liblapack.so.3 libopenblas.so.0; do
  name=$lib-$triplet
  if [[ -e $openblas/$lib ]] &&
     [[ $(update-alternatives --query "$name" 2>/dev/null | sed -n 's/^Value: //p') != "$openblas/$lib" ]]; then
    $SUDO update-alternatives --set "$name" "$openblas/$lib"
  fi
done
