// The 3-D view of one traced trial: view.html, one self-contained file (no network, no other
// file: the page script is ours, plain canvas 2-D, compiled into the binary from
// engine/assets/viewer.html) built from a trace.csv (engine/trace.h) and the robot model.
//
// What the page shows (docs/viewer.md): the robot's collision shapes (boxes, cylinders, the
// head's sphere) posed from the recorded torso pose X_WT and joint angles q through the model's
// forward kinematics (robot_model/kinematics.h; the same poses Bullet has, to rounding: the
// trace keeps 6 significant digits), the ball to scale at its recorded position, the field
// with a 0.5 m grid, the support polygon (the sole boxes' corners within 4 mm of the floor)
// and the ZMP reference, estimate and centre of pressure on the floor; play/pause, a time
// slider, speed, orbit and zoom, the phase; beside it the ZMP and CoM plots (support-sole
// frame S) and every joint's command, encoder reading and true angle at the slider's time.
//
// Frames: W the field (z up); S the support sole at the first cycle after the start phase
// (as the trace figures take it: the sole opposite the kick foot), fixed for the trial.
// Units: the data inside the page are SI except where named (mm, deg).
// Page hooks for tests: window.kbSetTime(t_s), and URL parameters t, az, el, dist, follow
// (robot|ball|fixed); the element #kb-probe holds JSON of the drawn frame (time, phase, the
// ball's centre and radius in page pixels).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "robot_model/robot_model.h"

namespace kickbench::engine {

struct ViewInfo {
  std::string title;  // e.g. "table3 / dmp_left, trial 17 (seed 1234)"
  // Shown under the title as "name: value" (the outcome row, the command that replays it).
  std::vector<std::pair<std::string, std::string>> facts;
};

// The HTML of the view of `trace_csv` (the text of a trace.csv; errors name `source`: a missing
// column, e.g. a trace written before the torso pose and joint angles were recorded, or a
// joint the model does not have). Thread-safe.
std::string TraceViewHtml(const robot_model::RobotModel& model, const std::string& trace_csv,
                          const std::string& source, const ViewInfo& info);

// Reads `trace_path`, writes TraceViewHtml to `view_path` atomically.
void WriteTraceView(const robot_model::RobotModel& model, const std::string& trace_path,
                    const std::string& view_path, const ViewInfo& info);

// A video of the trace (H.264 MP4, or any format ffmpeg picks by the file's extension, e.g.
// .gif) for places where HTML does not render: 640 x 480, 25 frames per second at half speed
// (every second control cycle), the view's camera (azimuth -55 deg, elevation 18 deg, 1.7 m from
// the torso, following it), every collision shape filled as its silhouette (the convex hull of
// its projected edge points) in depth order, the ball to scale, the carpet with its 0.5 m grid,
// the support polygon. Needs ffmpeg on PATH (the Debian package ffmpeg): without it a
// std::invalid_argument naming `option`. Written to a temporary file and renamed into place.
// Returns the number of frames.
int WriteTraceVideo(const robot_model::RobotModel& model, const std::string& trace_path,
                    const std::string& video_path, const std::string& option);

// The page template (engine/assets/viewer.html, compiled in).
const char* ViewerTemplate();

}  // namespace kickbench::engine
