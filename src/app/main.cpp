// warpreel: the mathematics of sampling, as animations.
#include <cstdio>
#include <exception>

#include <fmt/format.h>

#include "app/commands.h"
#include "app/memory.h"
#include "math/error.h"

int main(int argc, char** argv) {
  using namespace warpreel;
  TurnOffHugePages();  // a hint: the render goes on with them (see memory.cpp for why)
  KeepFreedMemory();   // the same
  CLI::App app{"warpreel: turn sampling warps into animations (MP4, WebM, GIF, SVG)", "warpreel"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", "warpreel 0.1.0");
  CommandRun run;
  AddRenderCommand(app, run);
  AddStageCommand(app, run);
  AddCheckCommand(app, run);
  AddListCommand(app, run);
  AddServeCommand(app, run);
  AddBenchCommand(app, run);
  AddJoinCommand(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (!run) {
      fmt::print("{}", app.help());
      return 0;
    }
    return run();
  } catch (const UserError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
}
