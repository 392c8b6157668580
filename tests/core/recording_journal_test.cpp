// The session journal (docs/recording.md "The bag and the journal (files)"):
// lines in the documented key order, a round trip, a torn last line, a kill.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "lapsurgie/recording/session_journal.hpp"
#include "recording_fixtures.hpp"

namespace lapsurgie::recording {
namespace {

using namespace lapsurgie::recording::testing;

std::vector<JournalEntry> sample_entries() {
  JournalEntry start{1'700'000'000'000'000'001, -1.0, JournalKind::session, "", "session_start", "started", {}};
  start.detail = {{"program", "lapsurgie-console"}, {"arguments", {"--demo", "--record", "x"}}, {"demo", true}};
  JournalEntry event{1'700'000'000'500'000'000, 12.25, JournalKind::fault, "left", "master_stale",
                     "MTML: no sample for 0.1 s", nlohmann::json::object()};
  JournalEntry engage{1'700'000'001'000'000'000, 0.0, JournalKind::operator_action, "right", "engage", "", {}};
  engage.detail = nlohmann::json::object();
  return {start, event, engage};
}

TEST(Journal, KindsSpellTheirNamesBothWays) {
  const std::vector<std::pair<JournalKind, std::string>> kinds = {
      {JournalKind::session, "session"},     {JournalKind::config, "config"},
      {JournalKind::calibration, "calibration"}, {JournalKind::event, "event"},
      {JournalKind::fault, "fault"},         {JournalKind::operator_action, "operator_action"},
      {JournalKind::recording, "recording"}, {JournalKind::video, "video"},
      {JournalKind::task, "task"},
  };
  for (const auto& [kind, name] : kinds) {
    EXPECT_EQ(to_string(kind), name);
    EXPECT_EQ(journal_kind_from_string(name), kind) << name;
  }
  EXPECT_FALSE(journal_kind_from_string("Session"));
  EXPECT_FALSE(journal_kind_from_string(""));
}

TEST(Journal, LinesKeepTheDocumentedKeysAndOrder) {
  const auto entries = sample_entries();
  EXPECT_EQ(journal_line(entries[1]),
            "{\"wall_ns\":1700000000500000000,\"loop_t\":12.25,\"kind\":\"fault\",\"arm\":\"left\","
            "\"name\":\"master_stale\",\"message\":\"MTML: no sample for 0.1 s\"}");
  // loop_t < 0, arm "" and an empty detail are left out.
  EXPECT_EQ(journal_line(JournalEntry{5, -1.0, JournalKind::video, "", "lost", "no video", {}}),
            "{\"wall_ns\":5,\"kind\":\"video\",\"name\":\"lost\",\"message\":\"no video\"}");
  const std::string line = journal_line(entries[0]);
  const std::string tail = ",\"message\":\"started\",\"detail\":" + entries[0].detail.dump() + "}";
  ASSERT_GT(line.size(), tail.size());
  EXPECT_EQ(line.substr(line.size() - tail.size()), tail) << line;
}

TEST(Journal, AppendedEntriesReadBackTheSame) {
  const auto file = fresh_directory("lapsurgie-journal") / "sub" / "session.jsonl";
  const auto entries = sample_entries();
  std::vector<std::string> heard;
  {
    auto journal = SessionJournal::open(file);
    ASSERT_TRUE(journal) << journal.error().message;
    journal.value()->add_listener([&](const JournalEntry& entry) { heard.push_back(entry.name); });
    for (const auto& entry : entries) journal.value()->append(entry);
    JournalEntry now{0, -1.0, JournalKind::recording, "", "recording_started", "", {}};
    journal.value()->append(now);
    journal.value()->sync();
    EXPECT_EQ(journal.value()->entries(), 4u);
    EXPECT_FALSE(journal.value()->failed());
    EXPECT_EQ(journal.value()->file(), file);
  }
  EXPECT_EQ(heard, (std::vector<std::string>{"session_start", "master_stale", "engage", "recording_started"}));
  auto contents = SessionJournal::read(file);
  ASSERT_TRUE(contents) << contents.error().message;
  ASSERT_EQ(contents->entries.size(), 4u);
  EXPECT_EQ(contents->skipped_lines, 0u);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& got = contents->entries[i];
    EXPECT_EQ(got.wall_ns, entries[i].wall_ns);
    EXPECT_EQ(got.loop_t, entries[i].loop_t);
    EXPECT_EQ(got.kind, entries[i].kind);
    EXPECT_EQ(got.arm, entries[i].arm);
    EXPECT_EQ(got.name, entries[i].name);
    EXPECT_EQ(got.message, entries[i].message);
    EXPECT_EQ(got.detail, entries[i].detail) << got.detail.dump();
  }
  EXPECT_GT(contents->entries[3].wall_ns, 1'700'000'001'000'000'000) << "wall_ns 0 is set to now";
  EXPECT_LT(contents->entries[3].loop_t, 0.0);
}

TEST(Journal, ATornLastLineIsSkippedAndCounted) {
  const auto file = fresh_directory("lapsurgie-journal") / "torn.jsonl";
  const auto entries = sample_entries();
  {
    std::ofstream out(file);
    out << journal_line(entries[0]) << "\n" << journal_line(entries[1]) << "\n";
    out << journal_line(entries[2]).substr(0, 30);  // a kill in the middle of write(2)
  }
  auto contents = SessionJournal::read(file);
  ASSERT_TRUE(contents) << contents.error().message;
  EXPECT_EQ(contents->entries.size(), 2u);
  EXPECT_EQ(contents->skipped_lines, 1u);
  // Appending again (--journal with the same file) keeps the torn line on its own.
  {
    auto journal = SessionJournal::open(file);
    ASSERT_TRUE(journal) << journal.error().message;
    journal.value()->append(entries[2]);
  }
  contents = SessionJournal::read(file);
  ASSERT_TRUE(contents) << contents.error().message;
  ASSERT_EQ(contents->entries.size(), 3u);
  EXPECT_EQ(contents->entries[2].name, "engage");
  EXPECT_EQ(contents->skipped_lines, 1u);
}

TEST(Journal, ALineThatIsNoEntryIsAnErrorNamingIt) {
  const auto file = fresh_directory("lapsurgie-journal") / "bad.jsonl";
  { std::ofstream(file) << journal_line(sample_entries()[0]) << "\n{\"wall_ns\":1,\"kind\":\"nonsense\",\"name\":\"x\"}\n"; }
  auto contents = SessionJournal::read(file);
  ASSERT_FALSE(contents);
  EXPECT_NE(contents.error().message.find("line 2"), std::string::npos) << contents.error().message;
  EXPECT_NE(contents.error().message.find("nonsense"), std::string::npos) << contents.error().message;
  EXPECT_FALSE(parse_journal_line("{\"kind\":\"event\",\"name\":\"x\"}"));  // no wall_ns
  EXPECT_FALSE(parse_journal_line("{\"wall_ns\":1,\"kind\":\"event\"}"));   // no name
  EXPECT_FALSE(parse_journal_line("[1]"));
}

TEST(Journal, EntriesSurviveAProcessThatDiesWithoutClosing) {
  const auto file = fresh_directory("lapsurgie-journal") / "killed.jsonl";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto journal = SessionJournal::open(file);
    if (!journal) ::_exit(3);
    for (int i = 0; i < 50; ++i)
      journal.value()->append(JournalEntry{1000 + i, -1.0, JournalKind::event, "", "e" + std::to_string(i), "", {}});
    ::_exit(0);  // no destructor, no fsync: what write(2) gave the kernel is in the file
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  auto contents = SessionJournal::read(file);
  ASSERT_TRUE(contents) << contents.error().message;
  ASSERT_EQ(contents->entries.size(), 50u);
  EXPECT_EQ(contents->entries[49].name, "e49");
}

TEST(Journal, DefaultFileIsUnderXdgStateHome) {
  const char* saved = std::getenv("XDG_STATE_HOME");
  const std::string restore = saved != nullptr ? saved : "";
  ::setenv("XDG_STATE_HOME", "/var/tmp/state-test", 1);
  const auto file = SessionJournal::default_file();
  if (saved != nullptr) ::setenv("XDG_STATE_HOME", restore.c_str(), 1); else ::unsetenv("XDG_STATE_HOME");
  EXPECT_EQ(file.parent_path(), fs::path("/var/tmp/state-test/lapsurgie/journal"));
  const std::string name = file.filename().string();
  const std::string suffix = "-" + std::to_string(::getpid()) + ".jsonl";
  ASSERT_EQ(name.size(), std::string("session-YYYYMMDD-HHMMSS").size() + suffix.size()) << name;
  EXPECT_EQ(name.rfind("session-", 0), 0u) << name;
  EXPECT_EQ(name.substr(name.size() - suffix.size()), suffix) << name;
  EXPECT_EQ(name[16], '-') << name;
}

}  // namespace
}  // namespace lapsurgie::recording
