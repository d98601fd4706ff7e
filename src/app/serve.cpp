// warpreel serve: a local page to scrub a scene's stages and turn its parameters live.
#include <csignal>
#include <memory>

#include <fmt/format.h>

#include "app/commands.h"
#include "serve/server.h"

namespace warpreel {
namespace {

serve::Server* g_server = nullptr;

// Ctrl-C ends the accept loop, so the process exits through main with status 0
extern "C" void StopOnSignal(int) {
  if (g_server) g_server->Stop();
}

int Run(const serve::Options& options) {
  serve::Server server(options);
  server.Bind();
  fmt::print(stderr, "serving {} at {}\n", options.scene, server.url());
  if (options.host != "127.0.0.1" && options.host != "localhost" && options.host != "::1")
    fmt::print(stderr, "note: --host {} lets other machines reach this page\n", options.host);
  g_server = &server;
  std::signal(SIGINT, StopOnSignal);
  std::signal(SIGTERM, StopOnSignal);
  server.Listen();
  g_server = nullptr;
  return 0;
}

}  // namespace

void AddServeCommand(CLI::App& root, CommandRun& run) {
  auto o = std::make_shared<serve::Options>();
  CLI::App* cmd = root.add_subcommand(
      "serve", "a local page to scrub a scene's stages and turn its parameters live");
  cmd->add_option("scene", o->scene,
                  "a .toml scene file or a built-in scene's name (warpreel list scenes)")
      ->capture_default_str();
  cmd->add_option("--port", o->port, "port to listen on (0: any free port)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--host", o->host,
                  "address to listen on; anything but loopback lets other machines in")
      ->capture_default_str();
  auto math = std::make_shared<std::string>("tex");
  cmd->add_option("--math", *math,
                  "tex: typeset the $...$ of labels with latex and dvisvgm (cached); plain: draw "
                  "their TeX source as text")
      ->check(CLI::IsMember({"tex", "plain"}))
      ->capture_default_str();
  cmd->callback([o, math, &run] {
    o->plain_math = *math == "plain";
    run = [o] { return Run(*o); };
  });
}

}  // namespace warpreel
