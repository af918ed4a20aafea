// Model overlays: a TOML file that says "this robot has these effects" (harness/effects.h)
// without editing code, given to `kick`, `sim`, `motor record` with --effects FILE and to a
// suite with the key `effects` (in [defaults] or per condition).
//
// Format (docs/effects.md): one table per effect, its parameters (with their units in the
// keys) and, for a joint effect, the joints it acts on:
//   [effects.backlash]
//   width_rad = 0.01
//   joints = ["LKneePitch", "LAnklePitch"]   # or legs = ["left"]; neither: every joint
//   [[effects.encoder_offset]]               # an array of tables: one per group of joints
//   offset_rad = 0.004
//   joints = ["LHipPitch"]
// Parameters left out keep their "off" value. Every error is one line naming the file, the
// line, the key, the expected and the received value.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "harness/effects.h"
#include "robot_model/robot_model.h"

namespace kickbench::engine {

// Parses an overlay's text (`source` names it in messages).
harness::EffectList ParseEffectsToml(const std::string& text, const std::string& source);
// Reads and parses the overlay at `path`.
harness::EffectList LoadEffectsFile(const std::string& path);

// The overlay as JSON, for manifests and context blocks: [{"effect", "joints", params...}].
nlohmann::json EffectsJson(const harness::EffectList& effects);

// The library as JSON and as a text table (`kickbench effects list [--json]`).
nlohmann::json EffectLibraryJson();
std::string EffectLibraryText();

}  // namespace kickbench::engine
