#pragma once

// The subcommands of the `takeoff` program. To add one:
//   1. write <name>_command.cc with `Subcommand Add<Name>Command(CLI::App&, const GlobalFlags&)`
//      that declares its flags (and nothing else) on a new CLI11 subcommand;
//   2. declare it below and list it in kCommandFactories in main.cc;
//   3. add the file to apps/takeoff/CMakeLists.txt and a test in tests/apps/.
// The run function maps flags to library Options in one place, calls the
// library, and returns an exit code; errors are thrown as takeoff::Error and
// turned into one line on stderr by main().

#include <CLI/CLI.hpp>
#include <functional>

namespace takeoff::app {

// Flags that every subcommand understands.
struct GlobalFlags {
  bool quiet = false;  // no progress bar
};

// A subcommand: its CLI11 node and what to do when it was chosen.
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Subcommand AddInfoCommand(CLI::App& parent, const GlobalFlags& global);
Subcommand AddSynthCommand(CLI::App& parent, const GlobalFlags& global);
Subcommand AddEvalCommand(CLI::App& parent, const GlobalFlags& global);
Subcommand AddBiomechCommand(CLI::App& parent, const GlobalFlags& global);
Subcommand AddEvidenceCommand(CLI::App& parent, const GlobalFlags& global);
Subcommand AddReportCommand(CLI::App& parent, const GlobalFlags& global);
Subcommand AddHistoryCommand(CLI::App& parent, const GlobalFlags& global);
Subcommand AddTrainCommand(CLI::App& parent, const GlobalFlags& global);
Subcommand AddAnalyzeCommand(CLI::App& parent, const GlobalFlags& global);
Subcommand AddLiveCommand(CLI::App& parent, const GlobalFlags& global);

}  // namespace takeoff::app
