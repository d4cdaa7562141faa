#!/bin/bash
# Independent re-solution of the first SDP of the H-/H-inf observer (fdi/synthesis/hminus_hinf.h:
# step A at the initial gains, L fixed, the concave terms linearised at V0) by CSDP (Debian
# coinor-csdp 6.2.0; CVXOPT is not installed on the reference machine): for each case,
# `fdi design --method robust-lmi --band w1,w2 --sdpa` writes the problem with the project's SDPA
# writer (solvers/sdpa_format.h; strict LMIs as non-strict: CSDP computes the supremum), CSDP solves
# it. The file minimises -beta^2, so minus CSDP's primal objective tr(C X) is an upper bound on beta^2
# (weak duality, for the primal X it reports feasible) and the last entry of its y (= the problem's
# x) the value at its y, which CSDP may return slightly infeasible (checked by the test's comparison
# only when CSDP reports Success).
# Output: csdp_beta2.txt, one line "model w1 w2 beta2_primal beta2_y" (17 digits) and CSDP's verdict
# and relative primal infeasibility in a comment;
# the .dat-s files beside it are the problems as solved. hminus_hinf_test.cpp compares with them.
# usage: bash tests/reference/hminus_hinf/make_reference.sh [path/to/fdi]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
fdi=${1:-$root/build/tools/fdi/fdi}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out="$here/csdp_beta2.txt"
echo "# CSDP $(dpkg-query -W -f='${Version}' coinor-csdp 2>/dev/null || echo '?') on the SDPA files here; regenerate: bash make_reference.sh" > "$out"
cd "$root"
while read -r m w1 w2; do
  "$fdi" design "tests/unit/synthesis/data/$m.toml" --method robust-lmi --band "$w1,$w2" -o "$tmp/$m.json" \
    --sdpa "$here/${m}_${w1}_${w2}.dat-s" > /dev/null || true
  csdp "$here/${m}_${w1}_${w2}.dat-s" "$tmp/$m.sol" > "$tmp/$m.log" || true
  beta2_y=$(head -1 "$tmp/$m.sol" | awk '{printf "%.17g", $NF}')
  beta2_primal=$(awk '/^Primal objective value:/ {printf "%.17g", -$4}' "$tmp/$m.log")
  verdict=$(grep -E '^(Success|Partial|Failure)' "$tmp/$m.log" | head -1)
  pinf=$(awk '/^Relative primal infeasibility:/ {print $4}' "$tmp/$m.log")
  echo "$m $w1 $w2 $beta2_primal $beta2_y # $verdict; relative primal infeasibility $pinf" >> "$out"
done <<'CASES'
robust_affine 0 2
robust_affine 1 3
robust_affine 0.5 1.5
robust_nonaffine 0 1
CASES
cat "$out"
