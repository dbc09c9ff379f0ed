#!/usr/bin/env bash
# The UR5e study beside arm6's on the same seeds (1-10 of docs/data/study-default): writes
# claims.md and claims_tests.csv (tauex experiment report on both, ur5e_E1-E3 standing for
# E1-E3) and compare.md (compare.py: volumes, scans and torque ratios per scene pair).
#
#   bash docs/data/study-ur5e/compare.sh [TAUEX]      TAUEX: the tauex binary (default: tauex)
set -euo pipefail
tauex=${1:-tauex}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
data=$(dirname "$here")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# arm6's runs of seeds 1-10 as a study of their own (aggregated only: every run is there)
arm6=$tmp/arm6
mkdir -p "$arm6"
cp -r "$data/study-default/explorable" "$arm6/"
n=0
for f in "$data"/study-default/runs/*/*/*.csv; do
  seed=$(basename "$f" .csv)
  [ "$seed" -le 10 ] || continue
  rel=${f#"$data/study-default/"}
  mkdir -p "$arm6/$(dirname "$rel")"
  cp "$f" "$arm6/$rel"
  n=$((n + 1))
done
[ "$n" -eq 240 ] || { echo "compare.sh: expected 240 arm6 runs of seeds 1-10, found $n" >&2; exit 1; }
"$tauex" experiment exploration --out "$arm6" --seeds 1-10 --jobs 1 --quiet >/dev/null

"$tauex" experiment report "$arm6=arm6" "$here=UR5e" --scene-as ur5e_E1=E1,ur5e_E2=E2,ur5e_E3=E3 \
  --out "$here/claims.md" --csv "$here/claims_tests.csv"
/usr/bin/python3 "$here/compare.py" "$arm6" "$here" >"$here/compare.md"
echo "wrote $here/claims.md, claims_tests.csv and compare.md"
