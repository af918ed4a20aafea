#!/usr/bin/env bash
# The main job (`make experiments`): runs every experiment that exists and writes its outputs
# under results/, with results/REPORT.md as the overview. Each experiment writes into a
# temporary directory that is renamed into place only when complete, so an interrupted run
# never leaves partial results looking complete; rerunning starts that experiment afresh.
# Usage: scripts/run_experiments.sh [BUILD_DIR]   (default build)
# The experiment suites (experiments/*.toml) are run by `kickbench run`, which keeps an
# interrupted suite's finished conditions and resumes there (docs/suites.md).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
kb="$build/kickbench"
[ -x "$kb" ] || { echo "run_experiments: $kb not found; run 'make experiments'" >&2; exit 2; }
mkdir -p results

# run_experiment NAME COMMAND...: COMMAND runs with $out set to a fresh directory.
run_experiment() {
  local name=$1; shift
  local final="results/$name" tmp="results/.$name.partial"
  rm -rf "$tmp"; mkdir -p "$tmp"
  echo "== $name"
  out="$tmp" "$@"
  rm -rf "$final"; mv "$tmp" "$final"
}

foundation() {
  "$kb" robot info --pose zero --json > "$out/robot_info_zero.json"
  "$kb" robot info --pose stand --json > "$out/robot_info_stand.json"
  "$kb" robot info --pose zero > "$out/robot_info_zero.txt"
  # The standing robot for 10 s with default noise, the ball rolled past it.
  "$kb" sim --duration-s 10 --seed 1 --ball-speed-m-s 2 --ball-direction-deg 30 \
      --trace "$out/standing_10s_trace.csv" --json > "$out/standing_10s.json"
  "$kb" sim --duration-s 10 --seed 1 --ball-speed-m-s 2 --ball-direction-deg 30 > "$out/standing_10s.txt"
  # Ball-roll checks: rolling without slip at 1, 2, 4 m/s, and a sliding launch.
  for v in 1 2 4; do
    for dir in 0 45 120; do
      "$kb" sim --duration-s 3 --seed 1 --ball-speed-m-s "$v" --ball-direction-deg "$dir" \
          --ball-start-m 1,0 > "$out/ball_roll_${v}ms_${dir}deg.txt"
    done
  done
  "$kb" sim --duration-s 3 --seed 1 --ball-speed-m-s 3 --sliding --ball-start-m 1,0 \
      > "$out/ball_slide_3ms.txt"
}

dmp_figures() {
  "$kb" dmp figures --out "$out" > "$out/log.txt"
}

# The motor experiments of the paper's Sect. 2 on the suspended simulated robot
# (docs/motor_model.md): step responses, the response delay (Fig. 1), the PT2 model's error
# on a walking-like motion (Tables 1 and 2, Fig. 2).
motor_experiments() {
  "$kb" motor record --out "$out/steps_robot0.csv" --seed 1 --robot-variant 0 > "$out/record.txt"
  "$kb" motor fit "$out/steps_robot0.csv" --substeps 2 --skip 2 --out "$out/pt2_robot0.toml" \
      > "$out/fit_robot0.txt"
  "$kb" motor delay --out "$out/delay" --seed 1 > "$out/delay.txt"
  # The same without encoder noise (quantisation only): the configured delays alone (all
  # motors in each trial, 11 times faster).
  "$kb" motor delay --out "$out/delay_noise_free" --seed 1 --no-noise --simultaneous \
      > "$out/delay_noise_free.txt"
  "$kb" motor evaluate --out "$out/evaluate" --seed 1 > "$out/evaluate.txt"
  # Sensitivity: a more converged Bullet solver (50 iterations; default: WorldConfig's).
  "$kb" motor evaluate --out "$out/evaluate_50_iterations" --seed 1 --solver-iterations 50 \
      > "$out/evaluate_50_iterations.txt"
}

run_experiment foundation foundation
# Every experiment suite (experiments/*.toml: the paper's Tables 3 and 4, 30 kicks per
# condition): `kickbench run` stages its results and resumes an interrupted run itself.
suites=()
# The paper's tables first, then the other studies, in the report's order.
for suite in experiments/table*.toml $(ls experiments/*.toml | grep -v '/table'); do
  name=$(basename "$suite" .toml)
  echo "== suite $name"
  "$kb" run "$suite" --out "results/$name" --threads 0
  suites+=("$name")
done
# The 3-D views of Table 3's notable trials (shortest, median, longest kick, first fall) per
# condition, each replayed bit for bit (docs/viewer.md); REPORT.html links them.
if [ -f results/table3/trials.csv ]; then
  for condition in $(tail -n +2 results/table3/trials.csv | cut -d, -f1 | sort -u); do
    "$kb" replay trial --suite experiments/table3.toml --condition "$condition" --notable \
        --trials-csv results/table3/trials.csv > "results/table3/$condition/notable_replays.txt"
  done
fi
if "$kb" dmp --help > /dev/null 2>&1; then run_experiment dmp_figures dmp_figures; fi
if "$kb" motor delay --help > /dev/null 2>&1; then run_experiment motor motor_experiments; fi
# The kick with the identified motor model: Table 3's DMP left kick whose ZMP estimator uses
# the PT2 parameters `motor fit` identified on the simulated robot (results/motor), not the
# PT2 model equivalent to the plant's servos.
kick_identified_motor() {
  "$kb" kick --kick dmp --leg left --name dmp_left --trials 30 --seed 1 \
      --motor-model results/motor/pt2_robot0.toml --out "$out" > "$out/kick.txt"
}
if [ -f results/motor/pt2_robot0.toml ]; then run_experiment kick_identified_motor kick_identified_motor; fi

# The release gate on the physics: three candidates against the checked-in baseline.
if [ -f results/baseline/manifest.json ]; then scripts/gate_demo.sh "$kb"; fi
# Measured data replayed in simulation, on synthetic data with a hidden effect (docs/measured_data.md).
scripts/replay_demo.sh "$kb"
# The discrepancy workflow on the paper's own measurements: Table 3 fitted, Table 4 predicted.
scripts/discrepancy_paper.sh "$kb"

# The overview, written by the program from the result directories (engine/overview.h).
"$kb" report --results results --suites "$(IFS=,; echo "${suites[*]}")"
