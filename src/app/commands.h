#pragma once
// Each subcommand adds itself to the parser; when it is chosen, its callback sets `run`.
#include <functional>

#include <CLI/CLI.hpp>

namespace warpreel {

using CommandRun = std::function<int()>;

void AddRenderCommand(CLI::App& root, CommandRun& run);
void AddStageCommand(CLI::App& root, CommandRun& run);
void AddCheckCommand(CLI::App& root, CommandRun& run);
void AddListCommand(CLI::App& root, CommandRun& run);
void AddServeCommand(CLI::App& root, CommandRun& run);
void AddBenchCommand(CLI::App& root, CommandRun& run);
void AddJoinCommand(CLI::App& root, CommandRun& run);

}  // namespace warpreel
