// Step-response files: the measurements the PT2 motor model is identified from (paper
// section 2.2), as recorded in simulation or exported from a real NAO. docs/motor_model.md.
//
// Format (CSV, comma separated, one header row, '#' lines and blank lines ignored):
//
//   # any context lines
//   joint,step_id,t_s,command_rad,measured_rad
//   LHipPitch,0,0.00,0.3,0.0
//   LHipPitch,0,0.01,0.3,0.0
//   ...
//
//   joint         joint name, [A-Za-z0-9_]+ (the NAO names, e.g. LHipPitch)
//   step_id       integer >= 0; one step response per (joint, step_id)
//   t_s           time since the step command was sent [s]; 100 Hz: the first sample at
//                 t = 0, consecutive samples one control period apart (+-20 %)
//   command_rad   the command sent in that cycle [rad] (the step: constant from t = 0 on)
//   measured_rad  the joint angle read in that cycle [rad]; at rest before the response
//
// The columns may come in any order; each of the five is required exactly once and no other
// column is allowed. Rows of one step response need not be contiguous but must be in time
// order. Every value must be finite. A step response needs at least `min_samples` samples.
//
// Errors: std::invalid_argument with a one-line message "step responses FILE:LINE: ...".
// Thread-safe (no shared state).
#pragma once

#include <iosfwd>
#include <span>
#include <string>
#include <vector>

namespace kickbench::robot_model {

// One step response: a command sequence and the measured joint angles, sampled once per
// control period, sample 0 at the step.
struct StepResponse {
  std::string joint;
  int step_id = 0;
  std::vector<double> t_s;            // (n) [s]
  std::vector<double> command_rad;    // (n) [rad]
  std::vector<double> measured_rad;   // (n) [rad]
  int first_line = 0;                 // line of its first row in the source file (0: none)
};

struct StepResponseReadOptions {
  double period_s = 0.01;  // expected sample spacing [s]
  int min_samples = 10;    // fewer samples in a step response is an error
};

// Parses `text` (the contents of a file called `source` in messages). Step responses are
// returned in order of first appearance.
std::vector<StepResponse> ParseStepResponses(const std::string& text, const std::string& source,
                                             const StepResponseReadOptions& options = {});

// Reads and parses the file at `path` (a missing file is an std::invalid_argument too).
std::vector<StepResponse> ReadStepResponses(const std::string& path,
                                            const StepResponseReadOptions& options = {});

// Writes `responses` in the format above: `context_lines` as '#' comment lines first, then
// the header and the rows; numbers in shortest round-trip form.
void WriteStepResponses(std::ostream& out, std::span<const StepResponse> responses,
                        std::span<const std::string> context_lines = {});
void WriteStepResponsesFile(const std::string& path, std::span<const StepResponse> responses,
                            std::span<const std::string> context_lines = {});

}  // namespace kickbench::robot_model
