// lapsurgie-study's commands: the CSV files are read and checked whole before
// the database is touched, and an import is one transaction, so a refused
// file leaves the database as it was.

#include "study_commands.hpp"

#include <cstdio>
#include <filesystem>
#include <string>

#include "lapsurgie/io/atomic_file.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/study/study_csv.hpp"
#include "lapsurgie/study/study_database.hpp"
#include "lapsurgie/study/study_statistics.hpp"

namespace lapsurgie::study_cli {
namespace {

constexpr int exit_ok = 0;
constexpr int exit_refused = 1;

int refused(const std::string& message) {
  std::fprintf(stderr, "lapsurgie-study: %s\n", message.c_str());
  return exit_refused;
}

// An existing database's study, never created (export and report only read).
Expected<std::pair<study::StudyDatabase, std::int64_t>> open_existing(const Arguments& args) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(args.db, ec))
    return Error{"study database " + args.db + ": no such file"};
  auto db = study::StudyDatabase::open(args.db);
  if (!db) return db.error();
  auto studies = db.value().studies();
  if (!studies) return studies.error();
  std::string names;
  for (const auto& info : *studies) {
    if (info.settings.name == args.study)
      return std::make_pair(std::move(db).value(), info.id);
    names += (names.empty() ? "" : ", ") + info.settings.name;
  }
  return Error{"study database " + args.db + ": no study '" + args.study + "' (it has: " +
               (names.empty() ? std::string("none") : names) + ")"};
}

}  // namespace

int run_import(const Arguments& args) {
  auto trials_text = io::read_text_file(*args.trials);
  if (!trials_text) return refused(trials_text.error().message);
  auto trials = study::parse_trials_csv(*trials_text, *args.trials);
  if (!trials) return refused(trials.error().message + "; nothing imported");
  study::StudyData data;
  data.participants = trials->participants;
  data.trials = trials->trials;
  if (args.tlx) {
    auto tlx_text = io::read_text_file(*args.tlx);
    if (!tlx_text) return refused(tlx_text.error().message);
    auto tlx = study::parse_tlx_csv(*tlx_text, *args.tlx);
    if (!tlx) return refused(tlx.error().message + "; nothing imported");
    data.questionnaires = std::move(tlx).value();
  }
  auto db = study::StudyDatabase::open(args.db);
  if (!db) return refused(db.error().message);
  study::StudySettings settings;
  settings.name = args.study;
  auto info = db.value().ensure_study(settings);
  if (!info) return refused(info.error().message);
  if (auto ok = db.value().import(info->id, data); !ok) {
    std::string files = *args.trials + (args.tlx ? " and " + *args.tlx : std::string());
    return refused(ok.error().message + " (from " + files + ")");
  }
  std::printf("imported %zu participants, %zu trials and %zu questionnaires into study '%s' of %s\n",
              data.participants.size(), data.trials.size(), data.questionnaires.size(),
              args.study.c_str(), args.db.c_str());
  return exit_ok;
}

int run_export(const Arguments& args) {
  auto opened = open_existing(args);
  if (!opened) return refused(opened.error().message);
  auto& [db, id] = opened.value();
  auto data = db.load(id);
  if (!data) return refused(data.error().message);
  if (auto ok = io::check_atomic_target(*args.trials); !ok) return refused(ok.error().message);
  if (auto ok = io::check_atomic_target(*args.tlx); !ok) return refused(ok.error().message);
  if (auto ok = io::write_file_atomically(*args.trials, study::write_trials_csv(*data)); !ok)
    return refused(ok.error().message);
  if (auto ok = io::write_file_atomically(*args.tlx, study::write_tlx_csv(*data)); !ok)
    return refused(ok.error().message);
  std::printf("exported %zu trials to %s and %zu questionnaires to %s from study '%s'\n",
              data->trials.size(), args.trials->c_str(), data->questionnaires.size(),
              args.tlx->c_str(), args.study.c_str());
  return exit_ok;
}

int run_report(const Arguments& args) {
  auto opened = open_existing(args);
  if (!opened) return refused(opened.error().message);
  auto& [db, id] = opened.value();
  auto data = db.load(id);
  if (!data) return refused(data.error().message);
  const auto statistics = study::compute_statistics(*data);
  std::string text;
  if (*args.format == "json") text = study::report_json(statistics);
  else if (*args.format == "markdown") text = study::report_markdown(statistics);
  else text = study::report_csv(statistics);
  std::fputs(text.c_str(), stdout);
  if (!text.empty() && text.back() != '\n') std::fputc('\n', stdout);
  return std::fflush(stdout) == 0 ? exit_ok : refused("cannot write the report to stdout");
}

}  // namespace lapsurgie::study_cli
