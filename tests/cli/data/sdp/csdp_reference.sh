#!/bin/bash
# Regenerates the CSDP figures of README.md: csdp (Debian coinor-csdp 6.2.0) on every .dat-s here.
# usage: bash tests/cli/data/sdp/csdp_reference.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
for f in "$here"/*.dat-s; do
  b=$(basename "$f" .dat-s)
  [ "$b" = truncated ] && continue
  echo "== $b: csdp $b.dat-s $b.sol"
  csdp "$f" "$tmp/$b.sol" | grep -E "^Success|^Failure|^Partial|objective value" || true
  echo "x (first line of $b.sol): $(head -1 "$tmp/$b.sol")"
done
rm -rf "$tmp"
