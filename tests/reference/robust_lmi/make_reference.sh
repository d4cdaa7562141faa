#!/bin/bash
# Independent re-solution of the robust LMI problems of fdi/synthesis/robust_lmi.h by CSDP (Debian
# coinor-csdp 6.2.0; CVXOPT is not installed on the reference machine): for each test model of
# tests/unit/synthesis/data, `fdi design --method robust-lmi --sdpa` writes the problem with the
# project's SDPA writer (solvers/sdpa_format.h; strict LMIs as non-strict: CSDP computes the infimum),
# CSDP solves it, and its y (= the problem's x; gamma is the last unknown) gives gamma.
# Output: csdp_gamma.txt, one line "model gamma" (17 digits) and CSDP's verdict in a comment; the
# .dat-s files beside it are the problems as solved. robust_lmi_test.cpp compares with them.
# usage: bash tests/reference/robust_lmi/make_reference.sh [path/to/fdi]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
fdi=${1:-$root/build/tools/fdi/fdi}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out="$here/csdp_gamma.txt"
echo "# CSDP $(dpkg-query -W -f='${Version}' coinor-csdp 2>/dev/null || echo '?') on the SDPA files here; regenerate: bash make_reference.sh" > "$out"
cd "$root"
for m in robust_affine robust_discrete robust_nonaffine; do
  "$fdi" design "tests/unit/synthesis/data/$m.toml" --method robust-lmi -o "$tmp/$m.json" \
    --sdpa "$here/$m.dat-s" > /dev/null || true
  csdp "$here/$m.dat-s" "$tmp/$m.sol" > "$tmp/$m.log" || true
  gamma=$(head -1 "$tmp/$m.sol" | awk '{printf "%.17g", $NF}')
  verdict=$(grep -E '^(Success|Partial|Failure)' "$tmp/$m.log" | head -1)
  echo "$m $gamma # $verdict" >> "$out"
done
cat "$out"
