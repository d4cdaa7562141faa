#!/bin/bash
# Independent re-solution of the robust LMI problems of fdi/synthesis/robust_lmi.h by CSDP (Debian
# coinor-csdp 6.2.0; CVXOPT is not installed on the reference machine): for each test model of
# tests/unit/synthesis/data, `fdi design --method robust-lmi --sdpa` writes the problem with the
# project's SDPA writer (solvers/sdpa_format.h; strict LMIs as non-strict: CSDP computes the infimum),
# CSDP solves it, and its y (= the problem's x; gamma is the last unknown) gives gamma.
# Output: csdp_gamma.txt, one line "model gamma" (17 digits) and CSDP's verdict in a comment; the
# .dat-s files beside it are the problems as solved; csdp_reference.txt the same for the two-channel problems of
# --reference exact (*_exact.dat-s; objective gamma_ud + gamma_f). robust_lmi_test.cpp compares with both.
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
# The two-channel problems of a dynamic reference (--reference exact: the nominal exact generator's Rf,
# normalised): CSDP's objective c'y = gamma_ud + gamma_f (c from the SDPA file, y from its solution).
out2="$here/csdp_reference.txt"
echo "# CSDP $(dpkg-query -W -f='${Version}' coinor-csdp 2>/dev/null || echo '?') on the *_exact.dat-s files here (--reference exact): model objective gamma_ud + gamma_f" > "$out2"
for m in robust_affine robust_discrete robust_nonaffine; do
  "$fdi" design "tests/unit/synthesis/data/$m.toml" --method robust-lmi --reference exact -o "$tmp/${m}_exact.json" \
    --sdpa "$here/${m}_exact.dat-s" > /dev/null || true
  csdp "$here/${m}_exact.dat-s" "$tmp/${m}_exact.sol" > "$tmp/${m}_exact.log" || true
  obj=$(python3 -c "
import sys
rows = [l for l in open(sys.argv[1]) if not l.startswith(('*', '\"'))]
c = [float(v) for v in rows[3].replace(',', ' ').replace('{', ' ').replace('}', ' ').split()]
y = [float(v) for v in open(sys.argv[2]).readline().split()]
print('%.17g' % sum(a * b for a, b in zip(c, y)))" "$here/${m}_exact.dat-s" "$tmp/${m}_exact.sol")
  verdict=$(grep -E '^(Success|Partial|Failure)' "$tmp/${m}_exact.log" | head -1)
  echo "$m $obj # $verdict" >> "$out2"
done
cat "$out2"
