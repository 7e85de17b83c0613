#pragma once

// The athlete's history: every analysis logged to a local SQLite database
// (docs/report.md has the schema).
//
// - Versioned schema: PRAGMA user_version holds the version; opening an
//   older database migrates it step by step, each step in one transaction;
//   a database of a newer version is refused rather than damaged.
// - WAL journal with synchronous=FULL: a committed analysis survives a crash
//   of the process or of the machine, and readers never block the writer.
// - One analysis = one transaction (the session and all its jumps), so a
//   killed process leaves either the whole analysis or none of it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "takeoff/io/analysis_file.h"

struct sqlite3;

namespace takeoff::report {

// The database of the environment: $TAKEOFF_HISTORY_DB when set, else
// $XDG_DATA_HOME/takeoff/history.db, else ~/.local/share/takeoff/history.db.
std::string DefaultHistoryPath();

// What is logged with an analysis besides its jumps.
struct SessionInfo {
  std::string athlete;             // name, not empty
  int64_t analysed_at_unix_s = 0;  // date of the session (UTC seconds)
  std::string clip;                // the video (as given)
  std::string outputs_dir;         // where the coach outputs went ("" if none)
};

// One jump of the history with its session.
struct HistoryJump {
  int64_t session_id = 0;
  std::string athlete;
  int64_t analysed_at_unix_s = 0;
  std::string analysed_at;  // ISO 8601 UTC, "2026-12-18T00:15:00Z"
  std::string clip;
  int jump_index = 0;               // 0-based within its session
  io::JumpRecord jump;              // every formats.md metric (what_if not kept)
  double takeoff_confidence = 0.0;  // see analysis_series.h JumpConfidence
  double flight_confidence = 0.0;
};

// One logged session (an analysis of one clip).
struct HistorySession {
  int64_t id = 0;
  std::string athlete;
  std::string analysed_at;
  std::string clip;
  int num_jumps = 0;
};

// An open history database. Not thread-safe; not copyable.
class HistoryDb {
 public:
  // Schema version this build writes.
  static constexpr int kSchemaVersion = 1;

  enum class Mode {
    kCreate,    // create the file (and its folder) when missing
    kExisting,  // throw InputError "no history database at 'PATH'" when missing
  };

  // Opens (and migrates) the database at `path`. Throws InputError for a file
  // that is not a takeoff history database or of a newer schema, and
  // takeoff::Error for SQLite failures, naming the path.
  explicit HistoryDb(const std::string& path, Mode mode = Mode::kCreate);
  ~HistoryDb();
  HistoryDb(const HistoryDb&) = delete;
  HistoryDb& operator=(const HistoryDb&) = delete;

  // Logs the analysis (the session and every jump) in one transaction;
  // returns the session id. Throws UsageError for an empty athlete name.
  int64_t LogAnalysis(const SessionInfo& session, const io::AnalysisFile& analysis);

  // Jumps in date order (then session, then jump), optionally of one athlete
  // and one skill.
  std::vector<HistoryJump> Jumps(const std::optional<std::string>& athlete,
                                 const std::optional<io::Skill>& skill) const;

  // Sessions in date order, optionally of one athlete.
  std::vector<HistorySession> Sessions(const std::optional<std::string>& athlete) const;

  // The schema version of the open database (kSchemaVersion after opening).
  int schema_version() const;
  // The database file.
  const std::string& path() const { return path_; }

 private:
  void Exec(const std::string& sql) const;
  void Migrate();

  std::string path_;
  sqlite3* db_ = nullptr;
};

// ISO 8601 UTC text of a unix time: "2026-12-18T00:15:00Z".
std::string IsoUtc(int64_t unix_time_s);
// Parses "YYYY-MM-DD", "YYYY-MM-DDTHH:MM" or "YYYY-MM-DDTHH:MM:SS" (a space
// may replace the T, a trailing Z is allowed; always UTC); nullopt when malformed.
std::optional<int64_t> ParseIsoUtc(const std::string& text);

}  // namespace takeoff::report
