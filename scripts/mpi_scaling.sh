#!/usr/bin/env bash
# The MPI scaling benchmark (docs/mpi.md): kicks per second of one suite run as ranks x
# threads on this machine, single process 1x1 and 1x2, under mpirun 1x2, 2x1 and
# oversubscribed 4x1 (every configuration REPEATS times, interleaved, so that drift of a shared
# machine spreads over all), the median of each; and the MPI overhead per trial, the median of
# what the worker ranks measure between two trials (KICKBENCH_MPI_STATS=1). Checks nothing:
# writes OUT/scaling.csv (every run: wall and CPU seconds of all processes) and OUT/scaling.md
# (the medians).
#   scripts/mpi_scaling.sh [BUILD] [OUT] [REPEATS] [KICKS]   (default build results/mpi_scaling 3 16)
set -euo pipefail
BUILD=${1:-build}
OUT=${2:-results/mpi_scaling}
REPEATS=${3:-3}
KICKS=${4:-16}
BIN="$BUILD/kickbench"
MPIRUN=${MPIRUN:-mpirun}
command -v "$MPIRUN" >/dev/null || { echo "mpi_scaling: $MPIRUN not found (scripts/install_deps.sh)" >&2; exit 2; }
[ -x "$BIN" ] || { echo "mpi_scaling: $BIN not found (build first)" >&2; exit 2; }
mkdir -p "$OUT"
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi

# Two conditions, the two kick types, the suite's default perturbations (some kicks fall and
# end early, which the dynamic load balancing is for).
suite="$OUT/scaling.toml"
cat > "$suite" <<TOML
[suite]
name = "mpi_scaling"
trials = $KICKS
seed = 7

[[conditions]]
name = "keyframe_left"
kick = "keyframe"
leg = "left"

[[conditions]]
name = "dmp_left"
kick = "dmp"
leg = "left"
TOML
kicks=$((2 * KICKS))

mpi=("$MPIRUN" -q --bind-to none)
configs=("single 1x1" "single 1x2" "mpirun 1x2" "mpirun 2x1" "mpirun 4x1")
run() {  # run CONFIG REPEAT: prints "wall_s cpu_s"; the MPI ranks' statistics into OUT/stats_*.txt
  local kind=${1% *} shape=${1#* } ranks threads
  ranks=${shape%x*}; threads=${shape#*x}
  local dir="$OUT/run_${kind}_${shape}" log="$OUT/stats_${kind}_${shape}_$2.txt"
  # Wall and CPU (user + system of every process the command waited for, all ranks).
  local timing=(/usr/bin/time -f "%e %U %S" -o "$OUT/time.txt")
  if [ "$kind" = single ]; then
    "${timing[@]}" "$BIN" run "$suite" --threads "$threads" --restart --out "$dir" >/dev/null 2>"$log"
  else
    KICKBENCH_MPI_STATS=1 "${timing[@]}" "${mpi[@]}" -np "$ranks" --oversubscribe "$BIN" run "$suite" --mpi \
      --threads "$threads" --restart --out "$dir" >/dev/null 2>"$log"
  fi
  awk '{ printf "%.3f %.3f\n", $1, $2 + $3 }' "$OUT/time.txt"
}

echo "config,repeat,kicks,wall_s,cpu_s,kicks_per_s,cpu_s_per_kick" > "$OUT/scaling.csv"
for r in $(seq 1 "$REPEATS"); do
  for c in "${configs[@]}"; do
    read -r wall cpu < <(run "$c" "$r")
    echo "$c,$r,$kicks,$wall,$cpu" | awk -F, '{ printf "%s,%s,%s,%s,%s,%.4f,%.4f\n", $1, $2, $3, $4, $5, $3 / $4, $5 / $3 }' \
      >> "$OUT/scaling.csv"
    echo "mpi_scaling: repeat $r, $c: $wall s wall, $cpu s CPU" >&2
  done
done
# Every configuration's files must be the single process's (nothing faster counts otherwise).
for c in "mpirun 1x2" "mpirun 2x1" "mpirun 4x1" "single 1x2"; do
  d="$OUT/run_${c% *}_${c#* }"
  cmp -s "$OUT/run_single_1x1/trials.csv" "$d/trials.csv" || { echo "mpi_scaling: $d/trials.csv differs" >&2; exit 1; }
done

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
{
  echo "| ranks x threads | runs | median kicks/s | min | max | relative to 1x2 (one process) | median CPU s per kick |"
  echo "|---|---:|---:|---:|---:|---:|---:|"
  base=$(awk -F, '$1 == "single 1x2" { print $6 }' "$OUT/scaling.csv" | median)
  for c in "${configs[@]}"; do
    vals=$(awk -F, -v c="$c" '$1 == c { print $6 }' "$OUT/scaling.csv")
    m=$(echo "$vals" | median)
    lo=$(echo "$vals" | sort -g | head -1); hi=$(echo "$vals" | sort -g | tail -1)
    cpu=$(awk -F, -v c="$c" '$1 == c { print $7 }' "$OUT/scaling.csv" | median)
    echo "$c $m $lo $hi $base $REPEATS $cpu" |
      awk '{ printf "| %s %s | %d | %.3f | %.3f | %.3f | %.1f %% | %.3f |\n", $1, $2, $7, $3, $4, $5, 100 * $3 / $6, $8 }'
  done
  echo
  echo "MPI overhead per trial (a worker thread's wait between two trials of one condition; median over runs):"
  for c in "mpirun 2x1" "mpirun 4x1"; do
    w=$(cat "$OUT"/stats_${c% *}_${c#* }_*.txt | grep -v "MPI rank 0:" |
        sed -n 's/.*waits for the next trial: \([0-9.]*\) ms each/\1/p' | median)
    t=$(cat "$OUT"/stats_${c% *}_${c#* }_*.txt | sed -n 's/.*trials (\([0-9.]*\) s each).*/\1/p' | median)
    echo "- $c: $w ms per trial (a kick took $t s of wall time on its thread)"
  done
} > "$OUT/scaling.md"
cat "$OUT/scaling.md"
