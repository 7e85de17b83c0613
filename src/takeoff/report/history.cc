#include "takeoff/report/history.h"

#include <sqlite3.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string_view>

#include "takeoff/core/error.h"
#include "takeoff/core/version.h"
#include "takeoff/report/analysis_series.h"

namespace takeoff::report {
namespace {

// migrations[v] takes a database of schema version v to v + 1.
const std::vector<std::string>& Migrations() {
  static const std::vector<std::string> migrations = {
      // 0 -> 1: athletes, sessions (one analysed clip each), jumps.
      R"sql(
CREATE TABLE athletes(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  created_at TEXT NOT NULL);
CREATE TABLE sessions(
  id INTEGER PRIMARY KEY,
  athlete_id INTEGER NOT NULL REFERENCES athletes(id),
  analysed_at TEXT NOT NULL,
  analysed_at_unix_s INTEGER NOT NULL,
  logged_at TEXT NOT NULL,
  clip_path TEXT NOT NULL,
  outputs_dir TEXT NOT NULL,
  video_fps REAL NOT NULL,
  video_width INTEGER NOT NULL,
  video_height INTEGER NOT NULL,
  video_frames INTEGER NOT NULL,
  athlete_height_m REAL NOT NULL,
  athlete_mass_kg REAL NOT NULL,
  athlete_sex TEXT NOT NULL,
  num_frames INTEGER NOT NULL,
  num_lost_frames INTEGER NOT NULL,
  takeoff_version TEXT NOT NULL);
CREATE TABLE jumps(
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  jump_index INTEGER NOT NULL,
  skill TEXT NOT NULL,
  skill_confidence REAL NOT NULL,
  start_frame INTEGER NOT NULL,
  takeoff_frame INTEGER NOT NULL,
  landing_frame INTEGER NOT NULL,
  end_frame INTEGER NOT NULL,
  takeoff_time_s REAL NOT NULL,
  landing_time_s REAL NOT NULL,
  flight_time_s REAL NOT NULL,
  takeoff_velocity_x_mps REAL NOT NULL,
  takeoff_velocity_y_mps REAL NOT NULL,
  takeoff_velocity_z_mps REAL NOT NULL,
  takeoff_speed_mps REAL NOT NULL,
  takeoff_angle_deg REAL NOT NULL,
  height_m REAL NOT NULL,
  height_from_flight_time_m REAL NOT NULL,
  com_peak_height_m REAL NOT NULL,
  distance_m REAL NOT NULL,
  somersault_deg REAL NOT NULL,
  twist_deg REAL NOT NULL,
  max_split_deg REAL NOT NULL,
  base_of_support_at_takeoff_m REAL NOT NULL,
  optimum_angle_deg REAL,
  rests_on_lost_frames INTEGER,
  num_lost_flight_frames INTEGER,
  takeoff_confidence REAL NOT NULL,
  flight_confidence REAL NOT NULL,
  UNIQUE(session_id, jump_index));
CREATE INDEX sessions_by_athlete ON sessions(athlete_id, analysed_at_unix_s);
CREATE INDEX jumps_by_skill ON jumps(skill);
)sql",
  };
  return migrations;
}

// A prepared statement, finalised on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& path) : path_(path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
      throw Error(ExitCode::kFailure, "history database '" + path + "': " + sqlite3_errmsg(db));
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void Bind(int i, double v) { sqlite3_bind_double(stmt_, i, v); }
  void Bind(int i, int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void Bind(int i, int v) { sqlite3_bind_int64(stmt_, i, v); }
  void Bind(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void BindNull(int i) { sqlite3_bind_null(stmt_, i); }
  // Makes the statement ready to run again with new bindings.
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  // Steps once; true when a row is available.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw Error(ExitCode::kFailure,
                "history database '" + path_ + "': " + sqlite3_errmsg(sqlite3_db_handle(stmt_)));
  }
  double Double(int c) const { return sqlite3_column_double(stmt_, c); }
  int64_t Int(int c) const { return sqlite3_column_int64(stmt_, c); }
  bool IsNull(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
  std::string Text(int c) const {
    const unsigned char* text = sqlite3_column_text(stmt_, c);
    return text ? reinterpret_cast<const char*>(text) : "";
  }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  std::string path_;
};

}  // namespace

std::string DefaultHistoryPath() {
  if (const char* env = std::getenv("TAKEOFF_HISTORY_DB"); env && *env) return env;
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) {
    return std::string(xdg) + "/takeoff/history.db";
  }
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : ".") + "/.local/share/takeoff/history.db";
}

std::string IsoUtc(int64_t unix_time_s) {
  const std::time_t t = static_cast<std::time_t>(unix_time_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::optional<int64_t> ParseIsoUtc(const std::string& text) {
  std::string s = text;
  if (!s.empty() && s.back() == 'Z') s.pop_back();
  int year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0;
  char sep = 'T';
  int used = 0;
  bool ok = false;
  if (s.size() == 10) {
    ok = std::sscanf(s.c_str(), "%4d-%2d-%2d%n", &year, &month, &day, &used) == 3;
  } else if (s.size() == 16) {
    ok = std::sscanf(s.c_str(), "%4d-%2d-%2d%c%2d:%2d%n", &year, &month, &day, &sep, &hour, &minute,
                     &used) == 6;
  } else if (s.size() == 19) {
    ok = std::sscanf(s.c_str(), "%4d-%2d-%2d%c%2d:%2d:%2d%n", &year, &month, &day, &sep, &hour,
                     &minute, &second, &used) == 7;
  }
  if (!ok || used != static_cast<int>(s.size()) || (sep != 'T' && sep != ' ')) return std::nullopt;
  if (year < 1970 || month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59 ||
      second > 60 || hour < 0 || minute < 0 || second < 0) {
    return std::nullopt;
  }
  std::tm tm{};
  tm.tm_year = year - 1900;
  tm.tm_mon = month - 1;
  tm.tm_mday = day;
  tm.tm_hour = hour;
  tm.tm_min = minute;
  tm.tm_sec = second;
  const std::time_t t = timegm(&tm);
  // timegm normalises 31 February into March: refuse dates that moved.
  std::tm back{};
  gmtime_r(&t, &back);
  if (back.tm_mday != day || back.tm_mon != month - 1) return std::nullopt;
  return static_cast<int64_t>(t);
}

HistoryDb::HistoryDb(const std::string& path, Mode mode) : path_(path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  if (!exists && mode == Mode::kExisting) {
    throw InputError("no history database at '" + path + "' (nothing logged yet; see --db)");
  }
  if (exists && fs::is_directory(path, ec)) {
    throw InputError("history database '" + path + "' is a directory");
  }
  if (!exists) {
    const fs::path parent = fs::path(path).parent_path();
    if (!parent.empty()) fs::create_directories(parent, ec);
  }
  const int flags =
      mode == Mode::kCreate ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READWRITE;
  if (sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error(ExitCode::kFailure, "cannot open history database '" + path + "': " + why);
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    // A file that is not SQLite fails here ("file is not a database").
    {
      Statement wal(db_, "PRAGMA journal_mode=WAL", path_);
      if (!wal.Step() || wal.Text(0) != "wal") {
        throw Error(ExitCode::kFailure, "history database '" + path + "': cannot switch to WAL");
      }
    }
    Exec("PRAGMA synchronous=FULL");
    Exec("PRAGMA foreign_keys=ON");
    Migrate();
  } catch (const Error& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    const std::string what = e.what();
    if (what.find("file is not a database") != std::string::npos) {
      throw InputError("'" + path + "' is not a takeoff history database (not SQLite)");
    }
    throw;
  }
}

HistoryDb::~HistoryDb() { sqlite3_close(db_); }

void HistoryDb::Exec(const std::string& sql) const {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string why = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw Error(ExitCode::kFailure, "history database '" + path_ + "': " + why);
  }
}

int HistoryDb::schema_version() const {
  Statement stmt(db_, "PRAGMA user_version", path_);
  return stmt.Step() ? static_cast<int>(stmt.Int(0)) : 0;
}

void HistoryDb::Migrate() {
  const std::vector<std::string>& migrations = Migrations();
  while (true) {
    Exec("BEGIN IMMEDIATE");
    try {
      const int version = schema_version();
      if (version == kSchemaVersion) {
        Exec("COMMIT");
        return;
      }
      if (version > kSchemaVersion || version < 0) {
        throw InputError("history database '" + path_ + "' has schema version " +
                         std::to_string(version) + ", newer than this takeoff's " +
                         std::to_string(kSchemaVersion) + "; use a newer takeoff");
      }
      if (version == 0) {
        Statement tables(db_, "SELECT count(*) FROM sqlite_master", path_);
        if (tables.Step() && tables.Int(0) > 0) {
          throw InputError("'" + path_ + "' is an SQLite database but not a takeoff history");
        }
      }
      Exec(migrations[static_cast<size_t>(version)]);
      Exec("PRAGMA user_version = " + std::to_string(version + 1));
      Exec("COMMIT");
    } catch (...) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }
}

int64_t HistoryDb::LogAnalysis(const SessionInfo& session, const io::AnalysisFile& analysis) {
  if (session.athlete.empty()) throw UsageError("the athlete's name must not be empty");
  const FrameTable table(analysis);
  Exec("BEGIN IMMEDIATE");
  try {
    const std::string now = IsoUtc(static_cast<int64_t>(std::time(nullptr)));
    {
      Statement insert(db_, "INSERT OR IGNORE INTO athletes(name, created_at) VALUES(?, ?)", path_);
      insert.Bind(1, session.athlete);
      insert.Bind(2, now);
      insert.Step();
    }
    int64_t athlete_id = 0;
    {
      Statement find(db_, "SELECT id FROM athletes WHERE name = ?", path_);
      find.Bind(1, session.athlete);
      if (!find.Step()) throw LogicError("athlete row vanished");
      athlete_id = find.Int(0);
    }
    int64_t session_id = 0;
    {
      Statement insert(
          db_,
          "INSERT INTO sessions(athlete_id, analysed_at, analysed_at_unix_s, logged_at,"
          " clip_path, outputs_dir, video_fps, video_width, video_height, video_frames,"
          " athlete_height_m, athlete_mass_kg, athlete_sex, num_frames, num_lost_frames,"
          " takeoff_version) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
          path_);
      int i = 1;
      insert.Bind(i++, athlete_id);
      insert.Bind(i++, IsoUtc(session.analysed_at_unix_s));
      insert.Bind(i++, session.analysed_at_unix_s);
      insert.Bind(i++, now);
      insert.Bind(i++, session.clip);
      insert.Bind(i++, session.outputs_dir);
      insert.Bind(i++, analysis.video.fps);
      insert.Bind(i++, analysis.video.width);
      insert.Bind(i++, analysis.video.height);
      insert.Bind(i++, analysis.video.frames);
      insert.Bind(i++, analysis.athlete.height_m);
      insert.Bind(i++, analysis.athlete.mass_kg);
      insert.Bind(i++, std::string(io::SexName(analysis.athlete.sex)));
      insert.Bind(i++, table.num_frames());
      insert.Bind(i++, table.num_lost());
      insert.Bind(i++, std::string(kVersion));
      insert.Step();
      session_id = sqlite3_last_insert_rowid(db_);
    }
    Statement insert(db_,
                     "INSERT INTO jumps(session_id, jump_index, skill, skill_confidence,"
                     " start_frame, takeoff_frame, landing_frame, end_frame, takeoff_time_s,"
                     " landing_time_s, flight_time_s, takeoff_velocity_x_mps,"
                     " takeoff_velocity_y_mps, takeoff_velocity_z_mps, takeoff_speed_mps,"
                     " takeoff_angle_deg, height_m, height_from_flight_time_m, com_peak_height_m,"
                     " distance_m, somersault_deg, twist_deg, max_split_deg,"
                     " base_of_support_at_takeoff_m, optimum_angle_deg, rests_on_lost_frames,"
                     " num_lost_flight_frames, takeoff_confidence, flight_confidence)"
                     " VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
                     path_);
    for (size_t n = 0; n < analysis.jumps.size(); ++n) {
      const io::JumpRecord& j = analysis.jumps[n];
      const JumpConfidence confidence = ConfidenceOf(j, table);
      int i = 1;
      insert.Bind(i++, session_id);
      insert.Bind(i++, static_cast<int64_t>(n));
      insert.Bind(i++, std::string(io::SkillName(j.skill)));
      insert.Bind(i++, j.skill_confidence);
      insert.Bind(i++, j.start_frame);
      insert.Bind(i++, j.takeoff_frame);
      insert.Bind(i++, j.landing_frame);
      insert.Bind(i++, j.end_frame);
      insert.Bind(i++, j.takeoff_time_s);
      insert.Bind(i++, j.landing_time_s);
      insert.Bind(i++, j.flight_time_s);
      insert.Bind(i++, j.takeoff_velocity_mps.x());
      insert.Bind(i++, j.takeoff_velocity_mps.y());
      insert.Bind(i++, j.takeoff_velocity_mps.z());
      insert.Bind(i++, j.takeoff_speed_mps);
      insert.Bind(i++, j.takeoff_angle_deg);
      insert.Bind(i++, j.height_m);
      insert.Bind(i++, j.height_from_flight_time_m);
      insert.Bind(i++, j.com_peak_height_m);
      insert.Bind(i++, j.distance_m);
      insert.Bind(i++, j.somersault_deg);
      insert.Bind(i++, j.twist_deg);
      insert.Bind(i++, j.max_split_deg);
      insert.Bind(i++, j.base_of_support_at_takeoff_m);
      if (j.optimum_angle_deg)
        insert.Bind(i++, *j.optimum_angle_deg);
      else
        insert.BindNull(i++);
      if (j.rests_on_lost_frames)
        insert.Bind(i++, *j.rests_on_lost_frames ? 1 : 0);
      else
        insert.BindNull(i++);
      if (j.num_lost_flight_frames)
        insert.Bind(i++, *j.num_lost_flight_frames);
      else
        insert.BindNull(i++);
      insert.Bind(i++, confidence.takeoff);
      insert.Bind(i++, confidence.flight);
      insert.Step();
      insert.Reset();
    }
    Exec("COMMIT");
    return session_id;
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<HistoryJump> HistoryDb::Jumps(const std::optional<std::string>& athlete,
                                          const std::optional<io::Skill>& skill) const {
  std::string sql =
      "SELECT s.id, a.name, s.analysed_at_unix_s, s.analysed_at, s.clip_path, j.jump_index,"
      " j.skill, j.skill_confidence, j.start_frame, j.takeoff_frame, j.landing_frame, j.end_frame,"
      " j.takeoff_time_s, j.landing_time_s, j.flight_time_s, j.takeoff_velocity_x_mps,"
      " j.takeoff_velocity_y_mps, j.takeoff_velocity_z_mps, j.takeoff_speed_mps,"
      " j.takeoff_angle_deg, j.height_m, j.height_from_flight_time_m, j.com_peak_height_m,"
      " j.distance_m, j.somersault_deg, j.twist_deg, j.max_split_deg,"
      " j.base_of_support_at_takeoff_m, j.optimum_angle_deg, j.rests_on_lost_frames,"
      " j.num_lost_flight_frames, j.takeoff_confidence, j.flight_confidence"
      " FROM jumps j JOIN sessions s ON j.session_id = s.id JOIN athletes a ON s.athlete_id = a.id"
      " WHERE (?1 IS NULL OR a.name = ?1) AND (?2 IS NULL OR j.skill = ?2)"
      " ORDER BY s.analysed_at_unix_s, s.id, j.jump_index";
  Statement stmt(db_, sql, path_);
  if (athlete)
    stmt.Bind(1, *athlete);
  else
    stmt.BindNull(1);
  if (skill)
    stmt.Bind(2, std::string(io::SkillName(*skill)));
  else
    stmt.BindNull(2);
  std::vector<HistoryJump> jumps;
  while (stmt.Step()) {
    HistoryJump h;
    int c = 0;
    h.session_id = stmt.Int(c++);
    h.athlete = stmt.Text(c++);
    h.analysed_at_unix_s = stmt.Int(c++);
    h.analysed_at = stmt.Text(c++);
    h.clip = stmt.Text(c++);
    h.jump_index = static_cast<int>(stmt.Int(c++));
    io::JumpRecord& j = h.jump;
    j.skill = io::ParseSkill(stmt.Text(c++)).value_or(io::Skill::kUnknown);
    j.skill_confidence = stmt.Double(c++);
    j.start_frame = stmt.Int(c++);
    j.takeoff_frame = stmt.Int(c++);
    j.landing_frame = stmt.Int(c++);
    j.end_frame = stmt.Int(c++);
    j.takeoff_time_s = stmt.Double(c++);
    j.landing_time_s = stmt.Double(c++);
    j.flight_time_s = stmt.Double(c++);
    j.takeoff_velocity_mps.x() = stmt.Double(c++);
    j.takeoff_velocity_mps.y() = stmt.Double(c++);
    j.takeoff_velocity_mps.z() = stmt.Double(c++);
    j.takeoff_speed_mps = stmt.Double(c++);
    j.takeoff_angle_deg = stmt.Double(c++);
    j.height_m = stmt.Double(c++);
    j.height_from_flight_time_m = stmt.Double(c++);
    j.com_peak_height_m = stmt.Double(c++);
    j.distance_m = stmt.Double(c++);
    j.somersault_deg = stmt.Double(c++);
    j.twist_deg = stmt.Double(c++);
    j.max_split_deg = stmt.Double(c++);
    j.base_of_support_at_takeoff_m = stmt.Double(c++);
    if (!stmt.IsNull(c)) j.optimum_angle_deg = stmt.Double(c);
    ++c;
    if (!stmt.IsNull(c)) j.rests_on_lost_frames = stmt.Int(c) != 0;
    ++c;
    if (!stmt.IsNull(c)) j.num_lost_flight_frames = stmt.Int(c);
    ++c;
    h.takeoff_confidence = stmt.Double(c++);
    h.flight_confidence = stmt.Double(c++);
    jumps.push_back(std::move(h));
  }
  return jumps;
}

std::vector<HistorySession> HistoryDb::Sessions(const std::optional<std::string>& athlete) const {
  Statement stmt(db_,
                 "SELECT s.id, a.name, s.analysed_at, s.clip_path,"
                 " (SELECT count(*) FROM jumps j WHERE j.session_id = s.id)"
                 " FROM sessions s JOIN athletes a ON s.athlete_id = a.id"
                 " WHERE (?1 IS NULL OR a.name = ?1) ORDER BY s.analysed_at_unix_s, s.id",
                 path_);
  if (athlete)
    stmt.Bind(1, *athlete);
  else
    stmt.BindNull(1);
  std::vector<HistorySession> sessions;
  while (stmt.Step()) {
    sessions.push_back(
        {stmt.Int(0), stmt.Text(1), stmt.Text(2), stmt.Text(3), static_cast<int>(stmt.Int(4))});
  }
  return sessions;
}

}  // namespace takeoff::report
