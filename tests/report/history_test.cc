// The history database: versioned schema, WAL, one transaction per
// analysis, date order, filters, refusing files it must not touch.

#include "takeoff/report/history.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "takeoff/core/error.h"
#include "takeoff/report/history_page.h"
#include "tests/report/synthetic_analysis.h"
#include "tests/testing/takeoff_program.h"

namespace takeoff::report {
namespace {

using testing::SyntheticAnalysis;
using testing::TempDir;

std::string Pragma(const std::string& path, const std::string& pragma) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, ("PRAGMA " + pragma).c_str(), -1, &stmt, nullptr), SQLITE_OK);
  std::string value;
  if (sqlite3_step(stmt) == SQLITE_ROW)
    value = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return value;
}

SessionInfo Session(const std::string& athlete, const std::string& date, const std::string& clip) {
  return {athlete, *ParseIsoUtc(date), clip, ""};
}

TEST(HistoryDb, CreatesAVersionedWalDatabaseInANewFolder) {
  TempDir dir;
  const std::string path = dir.File("deep/er/history.db");
  {
    HistoryDb db(path);
    EXPECT_EQ(db.schema_version(), HistoryDb::kSchemaVersion);
  }
  EXPECT_EQ(Pragma(path, "user_version"), "1");
  EXPECT_EQ(Pragma(path, "journal_mode"), "wal");
  EXPECT_EQ(Pragma(path, "integrity_check"), "ok");
}

TEST(HistoryDb, JumpsComeInDateOrderWhateverTheLoggingOrder) {
  TempDir dir;
  const std::string path = dir.File("h.db");
  {
    HistoryDb db(path);
    db.LogAnalysis(Session("Ann", "2026-03-02", "second.mp4"), SyntheticAnalysis());
    db.LogAnalysis(Session("Ann", "2026-03-01T09:30", "first.mp4"), SyntheticAnalysis());
    db.LogAnalysis(Session("Bob", "2026-02-01", "bob.mp4"), SyntheticAnalysis());
  }
  const HistoryDb db(path, HistoryDb::Mode::kExisting);  // reopened: it persisted
  const std::vector<HistoryJump> ann = db.Jumps(std::string("Ann"), std::nullopt);
  ASSERT_EQ(ann.size(), 2u);
  EXPECT_EQ(ann[0].clip, "first.mp4");
  EXPECT_EQ(ann[0].analysed_at, "2026-03-01T09:30:00Z");
  EXPECT_EQ(ann[1].clip, "second.mp4");
  EXPECT_EQ(db.Jumps(std::nullopt, std::nullopt).front().athlete, "Bob");
  EXPECT_EQ(db.Sessions(std::string("Ann")).size(), 2u);
  EXPECT_TRUE(db.Jumps(std::string("Ann"), io::Skill::kBackTuckSalto).empty());
  EXPECT_EQ(db.Jumps(std::string("Ann"), io::Skill::kTuckJump).size(), 2u);
}

TEST(HistoryDb, KeepsEveryJumpMetric) {
  TempDir dir;
  HistoryDb db(dir.File("h.db"));
  const io::AnalysisFile analysis = SyntheticAnalysis();
  db.LogAnalysis(Session("Ann", "2026-01-01", "c.mp4"), analysis);
  const std::vector<HistoryJump> jumps = db.Jumps(std::nullopt, std::nullopt);
  ASSERT_EQ(jumps.size(), 1u);
  io::JumpRecord expected = analysis.jumps[0];
  expected.what_if.clear();  // not kept
  expected.advice.reset();
  EXPECT_EQ(jumps[0].jump, expected);
  EXPECT_NEAR(jumps[0].flight_confidence, 0.95, 1e-12);
}

TEST(HistoryDb, FailedLogLeavesNothingBehind) {
  TempDir dir;
  HistoryDb db(dir.File("h.db"));
  db.LogAnalysis(Session("Ann", "2026-01-01", "a.mp4"), SyntheticAnalysis());
  io::AnalysisFile bad = SyntheticAnalysis();
  bad.frames.back().frame = 0;  // a repeated frame number: refused
  EXPECT_THROW(db.LogAnalysis(Session("Cy", "2026-01-02", "b.mp4"), bad), InputError);
  EXPECT_THROW(db.LogAnalysis(Session("", "2026-01-02", "b.mp4"), SyntheticAnalysis()), UsageError);
  EXPECT_EQ(db.Sessions(std::nullopt).size(), 1u);
}

TEST(HistoryDb, RefusesANewerSchema) {
  TempDir dir;
  const std::string path = dir.File("h.db");
  { HistoryDb db(path); }
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "PRAGMA user_version = 7", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  try {
    HistoryDb db(path);
    FAIL() << "opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 7"), std::string::npos) << e.what();
  }
}

TEST(HistoryDb, RefusesFilesThatAreNotItsDatabase) {
  TempDir dir;
  const std::string text = dir.Write("notes.db", "these are not the droids\n");
  EXPECT_THROW(HistoryDb db(text), InputError);
  EXPECT_EQ(testing::Slurp(text), "these are not the droids\n");
  const std::string other = dir.File("other.db");
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(other.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "CREATE TABLE t(x)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  EXPECT_THROW(HistoryDb db(other), InputError);
  EXPECT_THROW(HistoryDb db(dir.File("missing.db"), HistoryDb::Mode::kExisting), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.File("missing.db")));
}

TEST(IsoUtc, ParsesAndPrintsUtcDates) {
  EXPECT_EQ(ParseIsoUtc("1970-01-01"), 0);
  EXPECT_EQ(ParseIsoUtc("1970-01-02T00:00:01Z"), 86401);
  EXPECT_EQ(ParseIsoUtc("1970-01-01 00:01"), 60);
  EXPECT_FALSE(ParseIsoUtc("2026-02-30"));
  EXPECT_FALSE(ParseIsoUtc("yesterday"));
  EXPECT_FALSE(ParseIsoUtc("2026-1-1"));
  EXPECT_EQ(IsoUtc(*ParseIsoUtc("2026-12-18T00:15:00")), "2026-12-18T00:15:00Z");
}

TEST(HistoryPage, TableAndPageListEveryJump) {
  TempDir dir;
  HistoryDb db(dir.File("h.db"));
  db.LogAnalysis(Session("Ann", "2026-01-01", "a.mp4"), SyntheticAnalysis());
  db.LogAnalysis(Session("Ann", "2026-01-08", "b.mp4"), SyntheticAnalysis());
  const std::vector<HistoryJump> jumps = db.Jumps(std::nullopt, std::nullopt);
  const std::string table = HistoryTable(jumps);
  EXPECT_EQ(testing::Lines(table), 3);
  EXPECT_LT(table.find("a.mp4"), table.find("b.mp4"));
  const std::string page = HistoryHtml(jumps, "Ann");
  EXPECT_NE(page.find("data-skill=\"tuck_jump\""), std::string::npos);
  EXPECT_NE(page.find("<svg"), std::string::npos);
  EXPECT_EQ(page.find("<script"), std::string::npos);
}

}  // namespace
}  // namespace takeoff::report
