#!/usr/bin/env bash
# Measured data replayed in simulation (docs/measured_data.md), on data made by `kickbench
# synth` with a hidden effect: step responses of the left leg with a 1 deg backlash, and a
# ball track with a rolling drag; each replayed with the model as it is (the effect shows in
# the residuals) and with the effect added (back at the noise level). Writes
# results/replay_demo/ and results/replay_demo/summary.md; `kickbench report` shows it.
# Usage: scripts/replay_demo.sh [KICKBENCH_BINARY]   (default build/kickbench)
set -euo pipefail
cd "$(dirname "$0")/.."
kb=${1:-build/kickbench}
out=results/replay_demo
tmp=results/.replay_demo.partial
rm -rf "$tmp"; mkdir -p "$tmp"
printf '[effects.backlash]\nwidth_rad = 0.0175\nlegs = ["left"]\n' > "$tmp/backlash.toml"
printf '[effects.rolling_drag]\nrate_1_s = 0.3\n' > "$tmp/rolling_drag.toml"
"$kb" synth joints --out "$tmp/steps_plain.csv" --seed 3 > /dev/null
"$kb" synth joints --out "$tmp/steps_backlash.csv" --seed 3 --effects "$tmp/backlash.toml" \
    --truth "$tmp/steps_backlash_truth.json" > /dev/null
"$kb" synth ball --out "$tmp/track_plain.csv" --seed 4 > /dev/null
"$kb" synth ball --out "$tmp/track_drag.csv" --seed 4 --effects "$tmp/rolling_drag.toml" \
    --truth "$tmp/track_drag_truth.json" > /dev/null
rms() { sed -n 's/.*"rms_rad": \([0-9.e-]*\).*/\1/p' "$1/replay.json" | head -1; }
x_rms() { awk -F, '$1 == "ball_x_m" {printf "%.3f", $5}' "$1/residuals.csv"; }
"$kb" replay joints "$tmp/steps_plain.csv" --out "$tmp/joints_plain" > /dev/null
"$kb" replay joints "$tmp/steps_backlash.csv" --out "$tmp/joints_hidden" > /dev/null
"$kb" replay joints "$tmp/steps_backlash.csv" --out "$tmp/joints_found" --effects "$tmp/backlash.toml" > /dev/null
"$kb" replay ball "$tmp/track_plain.csv" --out "$tmp/ball_plain" > /dev/null
"$kb" replay ball "$tmp/track_drag.csv" --out "$tmp/ball_hidden" > /dev/null
"$kb" replay ball "$tmp/track_drag.csv" --out "$tmp/ball_found" --effects "$tmp/rolling_drag.toml" > /dev/null
deg() { awk -v r="$1" 'BEGIN { printf "%.4f", r * 180 / 3.141592653589793 }'; }
cat > "$tmp/summary.md" <<MD
## Measured data replayed in simulation

Synthetic measurements (\`kickbench synth\`, docs/measured_data.md) with a hidden effect,
replayed with the model as it is and with the effect added (residual: measured minus simulated).

| data | replayed with | rms residual |
|---|---|---:|
| left-leg step responses, no effect | the model | $(deg "$(rms "$tmp/joints_plain")") deg |
| left-leg step responses, 1 deg backlash hidden | the model | $(deg "$(rms "$tmp/joints_hidden")") deg |
| the same | the model + the backlash | $(deg "$(rms "$tmp/joints_found")") deg |
| ball track 2 m/s, no effect | the model | $(x_rms "$tmp/ball_plain") m (x) |
| ball track, rolling drag 0.3 1/s hidden | the model | $(x_rms "$tmp/ball_hidden") m (x) |
| the same | the model + the drag | $(x_rms "$tmp/ball_found") m (x) |

![hidden backlash: residuals](replay_demo/joints_hidden/residual_plot.png)
![hidden rolling drag: the track](replay_demo/ball_hidden/replay_plot.png)
MD
rm -rf "$out"; mv "$tmp" "$out"
echo "replay demo: wrote $out/summary.md"
