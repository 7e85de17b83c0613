#pragma once

// Errors raised at the boundaries of the library (files, flags, options).
//
// Every error carries a one-line message that says what is wrong, where, and
// when possible how to fix it, e.g.
//   cannot open video 'run.mp4': no such file
//   camera.json: .fx must be a positive number, got -3
// and the process exit code the command-line program returns for it.
// Expected trouble inside a frame (a lost athlete, an empty silhouette) is
// never an exception: it is a status value the pipeline acts on.

#include <stdexcept>
#include <string>

namespace takeoff {

// Process exit codes of the `takeoff` program.
enum class ExitCode : int {
  kSuccess = 0,
  kFailure = 1,   // anything not covered below (a bug, a full disk)
  kUsage = 2,     // unknown flag, bad flag value, invalid options
  kBadInput = 3,  // a file that is missing, unreadable, corrupt or malformed
};

// Base of every error the library throws on purpose.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

// A flag or option value that violates its constraint.
class UsageError : public Error {
 public:
  explicit UsageError(const std::string& message) : Error(ExitCode::kUsage, message) {}
};

// An Options struct whose Check() failed; the message names the field, the
// value and the violated constraint (`num_particles = 0; violated constraint num_particles > 0`).
class InvalidOptions : public UsageError {
 public:
  explicit InvalidOptions(const std::string& message) : UsageError(message) {}
};

// A bad input file: missing, a directory, empty, truncated, corrupt, malformed.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(ExitCode::kBadInput, message) {}
};

// A broken internal invariant (a bug); raised by TAKEOFF_CHECK.
class LogicError : public Error {
 public:
  explicit LogicError(const std::string& message) : Error(ExitCode::kFailure, message) {}
};

// Builds the message of a failed Options::Check():
// "<name> = <value>; violated constraint <constraint>".
std::string ViolatedConstraint(const std::string& name, double value,
                               const std::string& constraint);

// Throws InvalidOptions with ViolatedConstraint(...) unless `ok`.
void CheckOption(bool ok, const std::string& name, double value, const std::string& constraint);

}  // namespace takeoff
