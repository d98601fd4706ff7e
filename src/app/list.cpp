// warpreel list: the warps (domain, uniforms read, parameters and defaults) and the built-in
// scenes.
#include <fmt/format.h>

#include "app/commands.h"
#include "scene/builtin.h"
#include "scene/load.h"

namespace warpreel {
namespace {

void ListWarps() {
  fmt::print("{:<28} {:<22} {:>2}  {:<34} {}\n", "warp", "domain", "u", "parameters (default)",
             "what it does");
  for (const Warp* w : AllWarps()) {
    std::string params;
    const WarpParams defaults = w->defaults();
    for (const ParamSpec& p : w->params()) {
      if (!params.empty()) params += ", ";
      if (p.vector) {
        const Vec3& v = *defaults.Vector(p.name);
        params += fmt::format("{}=[{:g},{:g},{:g}]", p.name, v.x, v.y, v.z);
      } else {
        params += fmt::format("{}={:g}", p.name, *defaults.Scalar(p.name));
      }
    }
    fmt::print("{:<28} {:<22} {:>2}  {:<34} {}\n", w->name(), DomainName(w->domain()),
               w->dimension(), params.empty() ? "-" : params, w->description());
  }
}

void ListScenes() {
  for (const BuiltinScene& s : BuiltinScenes()) {
    std::string title;
    try {
      title = ParseScene(s.text, std::string(s.name), std::string(s.name)).title;
    } catch (const std::exception& e) {
      title = fmt::format("(does not load: {})", e.what());
    }
    fmt::print("{:<24} {}\n", s.name, title);
  }
}

}  // namespace

void AddListCommand(CLI::App& root, CommandRun& run) {
  auto what = std::make_shared<std::string>("all");
  CLI::App* cmd = root.add_subcommand("list", "list the warps and the built-in scenes");
  cmd->add_option("what", *what, "warps, scenes or all")
      ->check(CLI::IsMember({"warps", "scenes", "all"}))
      ->capture_default_str();
  cmd->callback([what, &run] {
    run = [what] {
      if (*what != "scenes") ListWarps();
      if (*what == "all") fmt::print("\n");
      if (*what != "warps") ListScenes();
      return 0;
    };
  });
}

}  // namespace warpreel
