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
for suite in experiments/*.toml; do
  name=$(basename "$suite" .toml)
  echo "== suite $name"
  "$kb" run "$suite" --out "results/$name" --threads 0
  suites+=("$name")
done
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

# The overview.
report=results/.REPORT.md.partial
{
  echo "# kickbench results"
  echo
  echo "Written by \`make experiments\` ($("$kb" --version)) on $(date -u +%Y-%m-%dT%H:%M:%SZ)."
  echo
  echo "## Foundation: the NAO V5 standing in Bullet, the SPL ball"
  echo
  echo "Robot description at the zero pose (results/foundation/robot_info_zero.json):"
  echo
  echo '```'
  head -5 results/foundation/robot_info_zero.txt
  echo '```'
  echo
  echo "Standing 10 s from the stand pose with default sensor noise, ball rolled at 2 m/s"
  echo "(trace: results/foundation/standing_10s_trace.csv):"
  echo
  echo '```'
  cat results/foundation/standing_10s.txt
  echo '```'
  echo
  echo "Ball rolled without slip (configured rolling deceleration 0.3 m/s^2), 3 s each:"
  echo
  echo '```'
  for f in results/foundation/ball_roll_*.txt results/foundation/ball_slide_3ms.txt; do
    printf '%-22s %s\n' "$(basename "$f" .txt)" "$(grep '^ball:' "$f")"
  done
  echo '```'
  # The suites' tables (our rows beside the paper's), with their figure links made
  # relative to results/.
  for name in "${suites[@]}"; do
    echo
    sed -E "s#\]\(([^)/][^):]*\.png)\)#](${name}/\1)#g" "results/$name/table.md"
  done
  if [ -d results/dmp_figures ]; then
    echo
    echo "## DMP figures (the paper's Figs. 4 and 5)"
    echo
    for png in results/dmp_figures/*.png; do
      [ -e "$png" ] && echo "![$(basename "$png" .png)](dmp_figures/$(basename "$png"))"
    done
  fi
  if [ -d results/motor ]; then
    echo
    echo "## Motor model (the paper's Sect. 2: Fig. 1, Tables 1 and 2, Fig. 2)"
    echo
    echo "All on the suspended simulated robot (torso held, legs hanging free); the simulated"
    echo "servo plays the NAO motor. Details: docs/motor_model.md; data in results/motor/."
    echo
    echo "### Motor response delay (Fig. 1), encoder noise as configured"
    echo
    cat results/motor/delay/delay.md
    echo
    echo "![Fig. 1](motor/delay/fig1_delay_histogram.png)"
    echo "![Fig. 1 zoom](motor/delay/fig1_delay_40ms.png)"
    echo
    echo "Without encoder noise (quantisation only; all 11 motors move in each trial):"
    echo
    sed -n '1,/^$/p' results/motor/delay_noise_free/delay.md
    echo
    echo "### PT2 model fit and evaluation (Tables 1 and 2, Fig. 2)"
    echo
    cat results/motor/evaluate/evaluation.md
    echo
    for png in results/motor/evaluate/*.png; do
      [ -e "$png" ] && echo "![$(basename "$png" .png)](motor/evaluate/$(basename "$png"))"
    done
    echo
    echo "Sensitivity: the same with 50 Bullet solver iterations (default: WorldConfig::solver_iterations),"
    echo "Tables 1 and 2:"
    echo
    cat results/motor/evaluate_50_iterations/table1.md
    echo
    cat results/motor/evaluate_50_iterations/table2.md
    echo
    echo "Tables 1 and 2 here compare a PT2 model with a simulated plant whose servos are PT2-like by"
    echo "construction (harness/actuator.h): a self-consistency check of the identification, not a"
    echo "measurement of a real NAO's motors."
  fi
  if [ -f results/kick_identified_motor/kick.txt ]; then
    echo
    echo "## The kick with the identified motor model"
    echo
    echo "Table 3's DMP left kick (seed 1, 30 kicks) with the ZMP estimator's PT2 model taken from"
    echo "\\`motor fit\\` (results/motor/pt2_robot0.toml) instead of the PT2 model equivalent to the"
    echo "plant's own servos (results/table3/dmp_left):"
    echo
    echo '```'
    echo "identified PT2 model:"
    head -2 results/kick_identified_motor/kick.txt
    echo '```'
    echo
    echo "The plant-equivalent PT2 model (Table 3's row):"
    echo
    grep -m1 '^| condition' results/table3/table.md || true
    grep -m1 '^|---' results/table3/table.md || true
    grep -m1 '`dmp_left`' results/table3/table.md || true
  fi
} > "$report"
mv "$report" results/REPORT.md
echo "run_experiments: wrote results/REPORT.md"
