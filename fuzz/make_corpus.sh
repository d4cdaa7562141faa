#!/usr/bin/env bash
# Rebuilds the seed corpus fuzz/corpus/<harness>/ from the repository's own inputs (designs/ and
# the test data): the files each reader is meant to read, plus the expressions of the model files
# for the expression compiler. Seeds are named after their source; run from anywhere.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
c="$root/fuzz/corpus"
rm -rf "$c"
mkdir -p "$c"/{model,expression,log,scenario,estimation,structure,runtime_design,engine_design}
seed() {  # seed HARNESS FILE: the file (its first 16 KB) under a name made from its path
  local name="${2#"$root"/}"
  head -c 16384 "$2" > "$c/$1/${name//\//_}"
}
cd "$root"
for f in $(git ls-files '*.toml'); do
  case "$(grep -m1 -o 'fdi-[a-z]*/1' "$f" || true)" in
    fdi-model/1) seed model "$root/$f" ;;
    fdi-scenario/1) seed scenario "$root/$f" ;;
    fdi-estimation/1) seed estimation "$root/$f" ;;
    fdi-structure/1) seed structure "$root/$f" ;;
  esac
done
for f in $(git ls-files 'tests/*.json' 'designs/*.json'); do
  if grep -q '"fdi-design/1"' "$f"; then seed runtime_design "$root/$f"; seed engine_design "$root/$f"; fi
done
for f in $(git ls-files 'tests/*.csv' 'designs/*.csv'); do seed log "$root/$f"; done
# Expressions: the quoted entries of the model files' matrices and parameters, one per seed.
n=0
for s in $(git ls-files 'designs/*model*.toml' 'tests/*.toml' | xargs grep -ho '"[^"]*[-+*/^(][^"]*"' | sort -u | tr ' ' '\001'); do
  printf '%s' "$(printf '%s' "${s:1:${#s}-2}" | tr '\001' ' ')" > "$c/expression/expr_$n"
  n=$((n + 1))
done
for h in "$c"/*; do echo "$(ls "$h" | wc -l) seeds in ${h#"$root"/}"; done
