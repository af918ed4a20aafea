// `kickbench view TRACE.csv [--out VIEW.html] [--video FILE.mp4]`: the 3-D view of a traced
// trial (engine/view.h) from its trace.csv, one self-contained HTML file; optionally a video. Traces are written by `kick --trace`,
// `run` (a condition's `trace = true`) and `replay trial`, each with its view.html beside it.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/view.h"

namespace kickbench::apps {
namespace {

struct ViewOptions {
  std::string trace;
  std::string out;
  std::string title;
  std::string robot;
  std::string video;
  bool no_html = false;
};

int RunView(const ViewOptions& o) {
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  const std::string out =
      o.out.empty() ? (std::filesystem::path(o.trace).parent_path() / "view.html").string() : o.out;
  engine::ViewInfo info;
  info.title = o.title.empty() ? "kickbench view of " + o.trace : o.title;
  if (!o.video.empty()) {
    const int frames = engine::WriteTraceVideo(model, o.trace, o.video, "option --video");
    std::printf("wrote %s (%d frames, 25 per second at half speed)\n", o.video.c_str(), frames);
  }
  if (o.no_html) return 0;
  engine::WriteTraceView(model, o.trace, out, info);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

}  // namespace

void RegisterViewCommand(CLI::App& app, CommandRegistry& registry) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* view = app.add_subcommand("view", "The 3-D view of a traced trial as one self-contained HTML file (docs/viewer.md)");
  view->add_option("trace", o->trace, "A trace.csv (kick --trace, run with trace = true, replay trial)")->required();
  view->add_option("--out", o->out, "The HTML file (default view.html beside the trace)");
  view->add_option("--title", o->title, "The page's title");
  view->add_option("--video", o->video,
                   "Also a video of the trial (.mp4: H.264; other extensions as ffmpeg picks, e.g. .gif) for places "
                   "where HTML does not render; needs ffmpeg");
  view->add_flag("--no-html", o->no_html, "Only the video (with --video)");
  AddRobotOption(view, &o->robot);
  registry.Add(view, [o] { return RunView(*o); });
}

}  // namespace kickbench::apps
