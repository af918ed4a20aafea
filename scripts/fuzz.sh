#!/usr/bin/env bash
# Runs every libFuzzer target of fuzz/ for a bounded time (docs/testing.md). Each target's seed
# corpus is made here from the repository's own files (suites, robot files, test data, the
# docs' format examples); the corpus a run grows is kept in BUILD/fuzz-runs/corpus/<target> for the
# next run. Crashes, exceptions other than an input error, hangs (10 s) and leaks are written
# to BUILD/fuzz-runs/artifacts/<target>/ and fail the script.
# Usage: scripts/fuzz.sh [BUILD=build-fuzz] [SECONDS_PER_TARGET=60] [TARGET...]
# FUZZ_RUNS=N ends a target after N executions if that comes first (default: the time only).
set -uo pipefail
root=${KICKBENCH_SOURCE_DIR:-$(cd "$(dirname "$0")/.." && pwd)}  # the seeds come from here
build=$(cd "${1:-build-fuzz}" && pwd)
seconds=${2:-60}
shift 2 2>/dev/null || shift $#
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(suite robot_sidecar robot_urdf keyframe_kick pt2_parameters stats_csv step_responses
           measured_kicks joint_log ball_track effects measured_plan gate_file demonstration kmc cli)
fi
work="$build/fuzz-runs"

# The 4-space indented block of a markdown file that starts with the line matching $2.
doc_block() { awk -v start="$2" 'found && !/^    / {exit} found || ($0 ~ start) {found=1; sub(/^    /, ""); print}' "$1"; }

# seeds TARGET DIR: writes the seed files of TARGET into DIR.
seeds() {
  local t=$1 d=$2
  case $t in
    suite) cp "$root"/experiments/*.toml "$root"/experiments/gate/gate_suite.toml "$d/" ;;
    robot_sidecar|pt2_parameters) cp "$root"/robot_model/data/*.toml "$d/" ;;
    robot_urdf) cp "$root"/robot_model/data/*.urdf "$d/" ;;
    keyframe_kick) cp "$root"/kickstack/data/*.toml "$d/" ;;
    stats_csv)
      for f in "$root"/tests/data/reference/*.csv "$root"/tests/stats/data/royston/*.csv "$root"/tests/data/r_oracle/*.csv; do
        cp "$f" "$d/$(basename "$(dirname "$f")")_$(basename "$f")"
      done
      head -c 4000 "$root/results/baseline/dmp_left/trials.csv" > "$d/baseline_trials.csv" ;;
    step_responses)
      { echo "# from docs/motor_model.md's format"; echo "joint,step_id,t_s,command_rad,measured_rad"
        for i in $(seq 0 14); do echo "LHipPitch,0,$(awk "BEGIN{print $i*0.01}"),0.3,$(awk "BEGIN{print 0.3*(1-exp(-$i/4))}")"; done
      } > "$d/steps.csv" ;;
    measured_kicks)
      doc_block "$root/docs/measured_data.md" '^    condition,ball_rest' > "$d/kicks.csv"
      head -c 2000 "$root/results/baseline/keyframe_left/trials.csv" > "$d/trials.csv" ;;
    joint_log)
      doc_block "$root/docs/measured_data.md" '^    # rig: suspended' > "$d/log.csv" ;;
    ball_track)
      { echo "t_s,ball_x_m,ball_y_m"; for i in $(seq 0 9); do awk "BEGIN{t=$i/30; print t \",\" 0.2+2*t-0.2*t*t \",\" 0.1*t}"; done; } > "$d/track.csv" ;;
    effects)
      awk '/^```toml/ {on=1; next} /^```/ {on=0} on' "$root/docs/effects.md" > "$d/overlay.toml"
      printf '[effects.backlash]\nwidth_rad = 0.0175\nlegs = ["left"]\n' > "$d/backlash.toml" ;;
    measured_plan)
      cp "$root"/experiments/discrepancy/*.toml "$d/"
      printf '[workflow]\nalpha = 0.05\nnull_samples = 10\n[[datasets]]\nkind = "kicks"\nfile = "kicks.csv"\nsuite = "suite.toml"\n[[datasets]]\nkind = "ball"\nfile = "track.csv"\nrole = "holdout"\n' > "$d/plan.toml" ;;
    gate_file)
      cp "$root"/experiments/gate/gate.toml "$d/"
      printf '[gate]\nsuite = "gate_suite.toml"\nstages = [3, 6]\nalpha = 0.1\n[margins]\ndistance_m = 0.1\n' > "$d/small.toml" ;;
    kmc) cp "$root"/tests/data/kmc/*.kmc "$d/" ;;
    demonstration)
      { echo "t_s,x_m,y_m,z_m"; for i in $(seq 0 20); do awk "BEGIN{t=$i*0.02; print t \",\" 0.1*t \",\" 0.05 \",\" 0.02*sin(t*7)}"; done; } > "$d/demo.csv" ;;
    cli)
      local n=0
      while IFS= read -r line; do
        n=$((n + 1)); printf '%s\n' $line > "$d/args_$n"
      done <<ARGS
robot info --json
robot info --pose stand
run $root/experiments/table3.toml --dry-run
run $root/experiments/variants.toml --dry-run --json
run $root/experiments/symmetry.toml --dry-run --threads 2
stats royston $root/tests/data/reference/royston_biv_seed1.csv --columns x1,x2
stats shapiro $root/tests/data/reference/royston_iris_setosa_4.csv --test sf
stats kicks $root/results/baseline/dmp_left/trials.csv --json
stats welch $root/results/baseline/dmp_left/trials.csv $root/results/baseline/keyframe_left/trials.csv
effects list --json
kick --kick keyframe --leg right --trials 30 --threads 2 --seed 7 --ball-offset-mm 10,-5 --engine swing_time_s=0.3
sim --duration-s 2 --ball-speed-m-s 1.5 --ball-direction-deg 30 --json
motor fit steps.csv --skip 3 --decay 0.85
compare a b --metric distance_m,falls --paired
gate --max-trials 30 --engine kick_speed=1.1
ARGS
      ;;
  esac
}

status=0
summary="$work/summary.txt"
mkdir -p "$work"
: > "$summary"
for t in "${targets[@]}"; do
  bin="$build/fuzz/${t}_fuzz"
  [ -x "$bin" ] || bin="$build/${t}_fuzz"
  if [ ! -x "$bin" ]; then echo "fuzz: $t: no binary ${t}_fuzz in $build" >&2; status=1; continue; fi
  corpus="$work/corpus/$t" seed_dir="$work/seeds/$t" artifacts="$work/artifacts/$t"
  rm -rf "$seed_dir"; mkdir -p "$corpus" "$seed_dir" "$artifacts"
  seeds "$t" "$seed_dir"
  log="$work/$t.log"
  "$bin" -max_total_time="$seconds" -runs="${FUZZ_RUNS:--1}" -timeout=10 -rss_limit_mb=4096 -close_fd_mask=3 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" "$seed_dir" > "$log" 2>&1
  rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  took=$(sed -n 's/.*Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  line="$t: ${runs:-?} executions in ${took:-?} s (limit ${seconds} s), exit $rc$( [ $rc -ne 0 ] && echo " (FINDING: see $log and $artifacts)")"
  echo "$line" | tee -a "$summary"
  [ $rc -eq 0 ] || status=1
done
exit $status
