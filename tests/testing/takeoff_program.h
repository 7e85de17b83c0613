#pragma once

// Runs the built `takeoff` program (TAKEOFF_BINARY) for end-to-end tests and
// captures its exit code, stdout and stderr.

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/testing/temp_dir.h"

namespace takeoff::testing {

// What one run of the program did.
struct ProgramRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// The whole contents of a file ("" when missing).
inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A path in single quotes for the shell.
inline std::string Quote(const std::string& path) { return "'" + path + "'"; }

// Number of lines (newline characters) in `text`.
inline int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// Runs `takeoff <args>` (args already shell-quoted), stdout and stderr into
// files of `dir`, stdin empty.
inline ProgramRun RunTakeoff(const TempDir& dir, const std::string& args) {
  const std::string command = std::string("'") + TAKEOFF_BINARY + "' " + args + " >'" +
                              dir.File("stdout") + "' 2>'" + dir.File("stderr") + "' </dev/null";
  const int status = std::system(command.c_str());
  ProgramRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = Slurp(dir.File("stdout"));
  run.err = Slurp(dir.File("stderr"));
  return run;
}

}  // namespace takeoff::testing
