// `takeoff history`: the athlete's progression from the history database,
// as a table on stdout and optionally a page of progression plots (--html).

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "takeoff/core/error.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/io/names.h"
#include "takeoff/report/history.h"
#include "takeoff/report/history_page.h"

namespace takeoff::app {
namespace {

struct HistoryFlags {
  std::string athlete;
  std::string skill;
  std::string db;    // "" : report::DefaultHistoryPath()
  std::string html;  // "" : no page
};

int RunHistory(const HistoryFlags& flags, const GlobalFlags& global) {
  std::optional<std::string> athlete;
  if (!flags.athlete.empty()) athlete = flags.athlete;
  std::optional<io::Skill> skill;
  if (!flags.skill.empty()) {
    skill = io::ParseSkill(flags.skill);
    if (!skill)
      throw UsageError("--skill: '" + flags.skill + "' is not a skill of docs/formats.md");
  }
  const std::string path = flags.db.empty() ? report::DefaultHistoryPath() : flags.db;
  const report::HistoryDb db(path, report::HistoryDb::Mode::kExisting);
  const std::vector<report::HistoryJump> jumps = db.Jumps(athlete, skill);
  std::fputs(report::HistoryTable(jumps).c_str(), stdout);
  if (!flags.html.empty()) {
    io::WriteFileAtomically(flags.html,
                            report::HistoryHtml(jumps, athlete ? *athlete : "all athletes"));
  }
  if (!global.quiet) {
    std::fprintf(stderr, "takeoff history: %zu jumps from %s%s\n", jumps.size(), path.c_str(),
                 flags.html.empty() ? "" : ("; wrote " + flags.html).c_str());
  }
  return 0;
}

}  // namespace

Subcommand AddHistoryCommand(CLI::App& parent, const GlobalFlags& global) {
  auto flags = std::make_shared<HistoryFlags>();
  CLI::App* app =
      parent.add_subcommand("history", "The athlete's progression from the history log");
  app->add_option("--athlete", flags->athlete, "Only this athlete");
  app->add_option("--skill", flags->skill, "Only this skill (e.g. tuck_jump)");
  app->add_option(
      "--db", flags->db,
      "History database (default $TAKEOFF_HISTORY_DB or ~/.local/share/takeoff/history.db)");
  app->add_option("--html", flags->html, "Also write a progression page here");
  return Subcommand{app, [flags, &global] { return RunHistory(*flags, global); }};
}

}  // namespace takeoff::app
