#!/usr/bin/env bash
# How the paper's claims depend on the primitive duration T, which the paper
# does not give (ours is 2 s, METHOD.md §7). Runs the paper's study once per T
# with fewer seeds, then tabulates the claims side by side.
#
#   bash scripts/sweep_primitive_duration.sh OUT [SEEDS] [T ...]
#
# Defaults: 5 seeds, T = 1 2 4 s (about 13 minutes on 2 cores). Needs a build
# (bash scripts/main.sh or scripts/test.sh first). Writes OUT/T<T>/ (one study
# folder each, resumable) and OUT/summary.md. BASE=FILE sweeps another study
# config (default configs/paper_sim.yaml; the committed docs/results/primitive_duration/
# was swept on configs/paper_sim_whole_box.yaml).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: sweep_primitive_duration.sh OUT [SEEDS] [T ...]}
seeds=${2:-5}
shift $(( $# >= 2 ? 2 : $# ))
durations=("$@")
[ ${#durations[@]} -gt 0 ] || durations=(1 2 4)
cli=build/src/coexplore/cli/coexplore
[ -x "$cli" ] || { echo "sweep: $cli not built; run bash scripts/main.sh first" >&2; exit 1; }
mkdir -p "$out"
for t in "${durations[@]}"; do
  dir="$out/T$t"
  mkdir -p "$dir"
  # The base config with the seed count and T replaced (planning is its last section).
  sed -e "s/^  seeds: .*/  seeds: $seeds/" "${BASE:-configs/paper_sim.yaml}" > "$dir/config.yaml.tmp"
  printf '  primitives:\n    duration: %s\n' "$t" >> "$dir/config.yaml.tmp"
  mv "$dir/config.yaml.tmp" "$dir/config.yaml"
  echo "sweep: T = $t s, $seeds seeds -> $dir"
  "$cli" study --config "$dir/config.yaml" --out "$dir/study"
done
/usr/bin/python3 python/sweep_summary.py "$out" "${durations[@]}"
echo "sweep: $out/summary.md"
