#!/usr/bin/env bash
# price.sh ROBOROUTE FILE.vrp...: for each instance, the proven optimum with crossings allowed
# and without (`--method exact`), and the improvement search's crossing-free plan at a fixed
# budget (`--method best --iterations 1000 --seed 1`). One CSV row per instance on stdout.
set -euo pipefail
rr=$1; shift
field() { python3 -c "import json,sys; p=json.load(sys.stdin); print(p['total_distance'], p['crossings'])"; }
echo "instance,allow,avoid,price_pct,best,best_crossings,proof_allow,proof_avoid"
for f in "$@"; do
  n=$(basename "$f" .vrp); e=$(mktemp)
  read -r allow _ < <("$rr" solve "$f" --method exact --crossings allow --json - 2>"$e" | field)
  pa=$(grep -o 'exact: proven optimal' "$e" >/dev/null && echo optimal || echo not-proven)
  read -r avoid _ < <("$rr" solve "$f" --method exact --crossings avoid --json - 2>"$e" | field)
  pv=$(grep -o 'exact: proven optimal' "$e" >/dev/null && echo optimal || echo not-proven)
  read -r best bx < <("$rr" solve "$f" --iterations 1000 --json - 2>/dev/null | field)
  price=$(python3 -c "print(f'{($avoid / $allow - 1) * 100:.3f}')")
  echo "$n,$allow,$avoid,$price,$best,$bx,$pa,$pv"
  rm -f "$e"
done
