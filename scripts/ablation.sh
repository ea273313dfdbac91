#!/usr/bin/env bash
# The ablation of the choices the paper leaves open (issue 16): the paper study
# once per variant of configs/ablation/variants.yaml, 10 seeds each, then the
# table OUT/summary.md. Resumable. Needs a build (bash scripts/main.sh).
#
#   bash scripts/ablation.sh [OUT] [--seeds N] [--only NAME ...] [--jobs N]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/ablation}
shift $(( $# >= 1 ? 1 : 0 ))
exec /usr/bin/python3 python/ablation.py configs/ablation/variants.yaml "$out" "$@"
