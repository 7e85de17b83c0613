// The `takeoff` command-line program: parses flags, runs one subcommand, and
// turns every error into one line on stderr and a distinct exit code
// (0 success, 2 usage error, 3 bad input, 1 any other failure).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.h"
#include "takeoff/core/error.h"
#include "takeoff/core/version.h"

namespace {

using takeoff::ExitCode;

int Fail(ExitCode code, const std::string& message) {
  std::fprintf(stderr, "takeoff: %s\n", message.c_str());
  return static_cast<int>(code);
}

// CLI11 messages can span lines; keep the first.
std::string FirstLine(const std::string& text) {
  const auto end = text.find('\n');
  return end == std::string::npos ? text : text.substr(0, end);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "takeoff: the biomechanics of a jump (3D pose, centre of mass, take-off angle and speed,\n"
      "height, distance, rotation, skill) from a video of one static camera.",
      "takeoff"};
  app.set_version_flag("--version", std::string("takeoff ") + takeoff::kVersion);
  app.require_subcommand(1);
  app.fallthrough();
  takeoff::app::GlobalFlags global;
  app.add_flag("-q,--quiet", global.quiet, "No progress bar on stderr");

  std::vector<takeoff::app::Subcommand> commands;
  commands.push_back(takeoff::app::AddInfoCommand(app, global));
  commands.push_back(takeoff::app::AddSynthCommand(app, global));
  commands.push_back(takeoff::app::AddEvalCommand(app, global));
  commands.push_back(takeoff::app::AddBiomechCommand(app, global));
  commands.push_back(takeoff::app::AddEvidenceCommand(app, global));
  commands.push_back(takeoff::app::AddReportCommand(app, global));
  commands.push_back(takeoff::app::AddHistoryCommand(app, global));
  commands.push_back(takeoff::app::AddTrainCommand(app, global));
  commands.push_back(takeoff::app::AddAnalyzeCommand(app, global));
  commands.push_back(takeoff::app::AddLiveCommand(app, global));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return Fail(ExitCode::kUsage, FirstLine(e.what()) + " (see takeoff --help)");
  }

  try {
    for (const auto& command : commands) {
      if (command.app->parsed()) return command.run();
    }
    return Fail(ExitCode::kUsage, "no subcommand given (see takeoff --help)");
  } catch (const takeoff::Error& e) {
    return Fail(e.code(), FirstLine(e.what()));
  } catch (const std::bad_alloc&) {
    return Fail(ExitCode::kFailure, "out of memory");
  } catch (const std::exception& e) {
    return Fail(ExitCode::kFailure, FirstLine(e.what()));
  }
}
