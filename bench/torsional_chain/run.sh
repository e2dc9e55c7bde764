#!/bin/bash
# bench/torsional_chain/run.sh: the torsional chain of ../shared/bench/ run side by side by netdae
# and by the hand-coded IDA+KLU reference (ida_chain --nvec fast --store probe), at
# N = 10, 100, 1000, 10000, each run a fresh process under /usr/bin/time -v, strictly one at a
# time, then a table (summarize.py): integration times, their ratio, model build, agreement of the
# final values, steps and peak memory.
#
# Usage: bench/torsional_chain/run.sh [N ...]        (from anywhere; default N: 10 100 1000 10000)
# Environment:
#   REPS=3          runs of each program per N (median); REPS_10000=3 for N >= 10000
#   NETDAE=...      the netdae binary (default: build-bench/netdae of this tree)
#   BUILD=...       build directory for the reference and the work files (default: build-bench)
#   MODULATION=shared|per-node   how the netlist computes the load modulation (make_chain.py)
#   EXTRA_REF=...   extra options for ida_chain (e.g. "--suppress-alg")
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
BUILD="${BUILD:-$root/build-bench}"
NETDAE="${NETDAE:-$BUILD/netdae}"
REF_SRC="${REF_SRC:-/work/shared/bench/ida_chain}"
REF_BUILD="$BUILD/ida_chain"
REF="$REF_BUILD/ida_chain"
REPS="${REPS:-3}"
REPS_10000="${REPS_10000:-3}"
MODULATION="${MODULATION:-shared}"
EXTRA_REF="${EXTRA_REF:-}"
PY=/usr/bin/python3
WORK="$BUILD/torsional_chain"
NS=("$@")
[ ${#NS[@]} -eq 0 ] && NS=(10 100 1000 10000)

[ -x "$NETDAE" ] || { echo "run.sh: no netdae at $NETDAE (build: cmake --build build-bench)" >&2; exit 2; }
if [ ! -x "$REF" ]; then
  echo "== building the reference into $REF_BUILD" >&2
  cmake -S "$REF_SRC" -B "$REF_BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$REF_BUILD" -j2 >/dev/null
fi
mkdir -p "$WORK"
log="$WORK/runs_$(date +%Y%m%d_%H%M%S)"
mkdir -p "$log"
echo "== logs in $log" >&2

for n in "${NS[@]}"; do
  model="$WORK/chain_$n.json"
  "$PY" "$here/make_chain.py" "$n" --modulation "$MODULATION" -o "$model"
  reps="$REPS"
  [ "$n" -ge 10000 ] && reps="$REPS_10000"
  for r in $(seq 1 "$reps"); do
    # Alternate the two programs so that a slow phase of the (shared) machine hits both.
    echo "== N=$n run $r/$reps: netdae" >&2
    /usr/bin/time -v "$NETDAE" run "$model" -o "$log/netdae_${n}_$r.csv" --stats -q \
      >"$log/netdae_${n}_$r.out" 2>"$log/netdae_${n}_$r.err" ||
      { echo "run.sh: netdae failed, see $log/netdae_${n}_$r.err:" >&2; head -3 "$log/netdae_${n}_$r.err" >&2; exit 1; }
    echo "== N=$n run $r/$reps: reference" >&2
    # shellcheck disable=SC2086
    /usr/bin/time -v "$REF" "$n" --nvec fast --store probe $EXTRA_REF \
      >"$log/ref_${n}_$r.out" 2>"$log/ref_${n}_$r.err" ||
      { echo "run.sh: the reference failed, see $log/ref_${n}_$r.err" >&2; exit 1; }
  done
done

{
  echo "# machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(free -g | awk '/Mem:/ {print $2}') GB"
  echo "# netdae $(git -C "$root" describe --always --dirty 2>/dev/null || echo '?'), modulation=$MODULATION; reference: ida_chain --nvec fast --store probe $EXTRA_REF"
} >"$log/info.txt"
"$PY" "$here/summarize.py" "$log"
