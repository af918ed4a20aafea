#!/usr/bin/env bash
# The main job (`make experiments`): runs every experiment that exists and writes its outputs
# under results/, with results/REPORT.md as the overview. Each experiment writes into a
# temporary directory that is renamed into place only when complete, so an interrupted run
# never leaves partial results looking complete; rerunning starts that experiment afresh.
# Usage: scripts/run_experiments.sh [BUILD_DIR]   (default build)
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

# The paper's Table 3 (the reference kick and its DMP imitation, left and right) and Table 4
# (the DMP kick generalised: ball 65 mm left, 80 mm forward, 3/4 and 1/2 kick speed), 30 kicks
# per condition on 2 threads (docs/kick_engine.md).
kick_table3() {
  for leg in left right; do
    for kick in keyframe dmp; do
      "$kb" kick --kick "$kick" --leg "$leg" --trials 30 --seed 1 --threads 2 \
          --out "$out/${kick}_$leg" | sed -n 2p >> "$out/table.txt"
    done
  done
  "$kb" kick --kick dmp --leg left --trials 30 --seed 1 --threads 2 --trace --out "$out/trace_dmp_left" \
      > /dev/null
}

kick_table4() {
  while read -r name offset fraction; do
    "$kb" kick --kick dmp --leg left --trials 30 --seed 1 --threads 2 --ball-offset-mm "$offset" \
        --speed-fraction "$fraction" --out "$out/$name" | sed -n 2p | sed "s/^dmp_left        /$(printf '%-16s' "$name")/" \
        >> "$out/table.txt"
  done <<'CONDITIONS'
left_ball 0,65 1.0
forward_ball 80,0 1.0
speed_3_4 0,0 0.75
speed_1_2 0,0 0.5
CONDITIONS
  # The issue's check: distance at 1/2 < 3/4 < full speed (full speed: Table 3's DMP left kick).
  "$kb" stats welch "$out/speed_1_2/trials.csv" "$out/speed_3_4/trials.csv" | sed -n 2p \
      | sed 's/^ */1\/2 < 3\/4 speed: /' >> "$out/welch.txt"
  if [ -e results/table3/dmp_left/trials.csv ]; then
    "$kb" stats welch "$out/speed_3_4/trials.csv" results/table3/dmp_left/trials.csv | sed -n 2p \
        | sed 's/^ */3\/4 < full speed: /' >> "$out/welch.txt"
  fi
}

run_experiment foundation foundation
run_experiment table3 kick_table3
run_experiment table4 kick_table4
if "$kb" dmp --help > /dev/null 2>&1; then run_experiment dmp_figures dmp_figures; fi
if "$kb" motor delay --help > /dev/null 2>&1; then run_experiment motor motor_experiments; fi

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
  header="condition        kicks falls    dist_m angle_deg        location_cm        H         p normal"
  echo
  echo "## The paper's Table 3: the reference kick and its DMP imitation"
  echo
  echo "Ours (30 kicks each, seed 1; location = mean rest position relative to the ball start, cm, (lateral, forward)):"
  echo
  echo '```'
  echo "$header"
  cat results/table3/table.txt
  echo '```'
  echo
  echo "The paper's (real NAO; \"B-Human\" = the reference kick):"
  echo
  echo "| | B-Human left | Imitated left | B-Human right | Imitated right |"
  echo "|---|---|---|---|---|"
  echo "| Avg. distance | 5.3 m (*) | 4.3 m | 4.61 m | 3.6 m |"
  echo "| Avg. angular deviation | 5.62 deg | 8.06 deg | 9.69 deg | 7.48 deg |"
  echo "| Avg. ball location (cm) | (-2.53, 496.93) | (-1.63, 430.03) | (7.52, 453.53) | (4.41, 361.56) |"
  echo "| Royston H | 4.48 | 0.407 | 1.62 | 3.08 (**) |"
  echo "| Royston p | 0.106 | 0.812 | 0.43 | 0.000062 (**) |"
  echo "| Normal | yes | yes | yes | no |"
  echo
  echo "(*) inconsistent with its own mean location: 496.93 cm forward at 5.62 deg mean deviation is about 5.0 m."
  echo "(**) inconsistent: H = 3.08 from a chi-square with e in [1, 2.03] degrees of freedom gives p = 0.079..0.22, not 0.000062."
  echo
  echo "Ball rest positions (the paper's Fig. 7; red +: ball starts):"
  echo
  for d in results/table3/*/; do
    [ -e "$d/rest_positions.png" ] && echo "![$(basename "$d")](table3/$(basename "$d")/rest_positions.png)"
  done
  echo
  echo "Trace of one DMP kick (trial 0, left): ZMP against its reference, and the robot at the key moments:"
  echo
  for png in zmp_x zmp_y robot_side robot_front; do
    [ -e "results/table3/trace_dmp_left/$png.png" ] && echo "![$png](table3/trace_dmp_left/$png.png)"
  done
  echo
  echo "## The paper's Table 4: the DMP kick generalised (left leg)"
  echo
  echo '```'
  echo "$header"
  cat results/table4/table.txt
  echo '```'
  if [ -e results/table4/welch.txt ]; then
    echo
    echo "Welch t tests of the distances (\`kickbench stats welch\`):"
    echo
    echo '```'
    cat results/table4/welch.txt
    echo '```'
  fi
  echo
  echo "| | Left ball | Forward ball | 3/4 speed | 1/2 speed |"
  echo "|---|---|---|---|---|"
  echo "| Avg. distance | 1.31 m | 3.29 m | 2.4 m | 1.83 m |"
  echo "| Avg. angular deviation | 5.91 deg | 4.98 deg | 5.83 deg | 4.73 deg |"
  echo "| Avg. ball location (cm) | (12.63, 130.93) | (22.87, 328.0) | (5.44, 239.16) | (2.96, 182.90) |"
  echo "| Royston H | 6.17 | 1.15 | 3.65 | 3.43 |"
  echo "| Royston p | 0.04 | 0.56 | 0.144 | 0.142 |"
  echo "| Normal | no | yes | yes | yes |"
  echo
  for d in results/table4/*/; do
    [ -e "$d/rest_positions.png" ] && echo "![$(basename "$d")](table4/$(basename "$d")/rest_positions.png)"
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
  fi
} > "$report"
mv "$report" results/REPORT.md
echo "run_experiments: wrote results/REPORT.md"
