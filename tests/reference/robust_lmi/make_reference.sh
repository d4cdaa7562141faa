#!/bin/bash
# Independent re-solution of the robust LMI problems of fdi/synthesis/robust_lmi.h by CSDP (Debian
# coinor-csdp 6.2.0; cvxopt_reference.py re-solves the same files by CVXOPT: cvxopt.txt): for each test model of
# tests/unit/synthesis/data, `fdi design --method robust-lmi --sdpa` writes the problem with the
# project's SDPA writer (solvers/sdpa_format.h; strict LMIs as non-strict: CSDP computes the infimum),
# CSDP solves it, and its y (= the problem's x; gamma is the last unknown) gives gamma.
# Output: csdp_gamma.txt, one line "model gamma" (17 digits) and CSDP's verdict in a comment; the
# .dat-s files beside it are the problems as solved; csdp_reference.txt the same for the two-channel problems of
# --reference exact (*_exact.dat-s; objective gamma_ud + gamma_f), csdp_coupled.txt for its coupled stage
# (*_coupled.dat-s). robust_lmi_test.cpp and robust_lmi_coupled_test.cpp compare with them.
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
# *_exact.dat-s: the block-diagonal stage's problems P = diag(P1, P2, P3), as fdi design --sdpa wrote them
# before the coupled stage (788a266; its --sdpa now writes the problem of the filter returned): kept as data
# and solved as they are. *_coupled.dat-s: the coupled stage's problems (one full Lyapunov matrix),
# written now by fdi design --reference exact --sdpa (robust_nonaffine: CSDP only "Partial Success": left out).
objective() {
  python3 -c "
import sys
rows = [l for l in open(sys.argv[1]) if not l.startswith(('*', '\"'))]
c = [float(v) for v in rows[3].replace(',', ' ').replace('{', ' ').replace('}', ' ').split()]
y = [float(v) for v in open(sys.argv[2]).readline().split()]
print('%.17g' % sum(a * b for a, b in zip(c, y)))" "$1" "$2"
}
out2="$here/csdp_reference.txt"
echo "# CSDP $(dpkg-query -W -f='${Version}' coinor-csdp 2>/dev/null || echo '?') on the *_exact.dat-s files here (--reference exact): model objective gamma_ud + gamma_f" > "$out2"
for m in robust_affine robust_discrete robust_nonaffine; do
  csdp "$here/${m}_exact.dat-s" "$tmp/${m}_exact.sol" > "$tmp/${m}_exact.log" || true
  verdict=$(grep -E '^(Success|Partial|Failure)' "$tmp/${m}_exact.log" | head -1)
  echo "$m $(objective "$here/${m}_exact.dat-s" "$tmp/${m}_exact.sol") # $verdict" >> "$out2"
done
cat "$out2"
out3="$here/csdp_coupled.txt"
echo "# CSDP $(dpkg-query -W -f='${Version}' coinor-csdp 2>/dev/null || echo '?') on the *_coupled.dat-s files here (--reference exact, coupled stage): model objective gamma_ud + gamma_f" > "$out3"
for m in robust_affine robust_discrete; do
  "$fdi" design "tests/unit/synthesis/data/$m.toml" --method robust-lmi --reference exact -o "$tmp/${m}_coupled.json" \
    --sdpa "$here/${m}_coupled.dat-s" > /dev/null || true
  csdp "$here/${m}_coupled.dat-s" "$tmp/${m}_coupled.sol" > "$tmp/${m}_coupled.log" || true
  verdict=$(grep -E '^(Success|Partial|Failure)' "$tmp/${m}_coupled.log" | head -1)
  echo "$m $(objective "$here/${m}_coupled.dat-s" "$tmp/${m}_coupled.sol") # $verdict" >> "$out3"
done
cat "$out3"
