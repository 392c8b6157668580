// The study database (docs/study.md, "The study database and its files"):
// schema version and WAL in the file's header, refusals with their messages,
// persistence across reopening, all-or-nothing import, the platform order.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <random>
#include <set>

#include "lapsurgie/study/study_database.hpp"

namespace fs = std::filesystem;
namespace study = lapsurgie::study;

namespace {

class StudyDatabaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() /
                 ("lapsurgie-studydb-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  fs::path file() const { return directory_ / "study.sqlite"; }

  study::StudyDatabase open() {
    auto db = study::StudyDatabase::open(file());
    EXPECT_TRUE(db.has_value()) << db.error().message;
    return std::move(db).value();
  }

  // A big-endian 32-bit field of the SQLite file header (the file format's offsets).
  std::uint32_t header_u32(std::size_t offset) const {
    std::ifstream in(file(), std::ios::binary);
    std::array<unsigned char, 100> header{};
    in.read(reinterpret_cast<char*>(header.data()), 100);
    return (std::uint32_t{header[offset]} << 24) | (std::uint32_t{header[offset + 1]} << 16) |
           (std::uint32_t{header[offset + 2]} << 8) | std::uint32_t{header[offset + 3]};
  }
  int header_byte(std::size_t offset) const {
    std::ifstream in(file(), std::ios::binary);
    in.seekg(static_cast<std::streamoff>(offset));
    return in.get();
  }

  fs::path directory_;
};

study::Trial trial(const std::string& code, study::Platform platform, int number, bool official,
                   double time_s, study::ErrorCounts errors = {}) {
  return study::Trial{code, platform, number, official, time_s, errors};
}

void expect_same(const study::StudyData& a, const study::StudyData& b) {
  ASSERT_EQ(a.participants.size(), b.participants.size());
  for (std::size_t i = 0; i < a.participants.size(); ++i) {
    EXPECT_EQ(a.participants[i].code, b.participants[i].code);
    EXPECT_EQ(a.participants[i].group, b.participants[i].group);
  }
  ASSERT_EQ(a.trials.size(), b.trials.size());
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    EXPECT_EQ(a.trials[i].participant, b.trials[i].participant) << i;
    EXPECT_EQ(a.trials[i].platform, b.trials[i].platform) << i;
    EXPECT_EQ(a.trials[i].number, b.trials[i].number) << i;
    EXPECT_EQ(a.trials[i].official, b.trials[i].official) << i;
    EXPECT_EQ(a.trials[i].time_s, b.trials[i].time_s) << i;
    EXPECT_EQ(a.trials[i].errors, b.trials[i].errors) << i;
  }
  ASSERT_EQ(a.questionnaires.size(), b.questionnaires.size());
  for (std::size_t i = 0; i < a.questionnaires.size(); ++i) {
    EXPECT_EQ(a.questionnaires[i].participant, b.questionnaires[i].participant);
    EXPECT_EQ(a.questionnaires[i].platform, b.questionnaires[i].platform);
    EXPECT_EQ(a.questionnaires[i].scores, b.questionnaires[i].scores);
  }
}

study::StudyData sample() {
  study::StudyData data;
  data.participants = {{"S02", study::Group::surgeon}, {"N01", study::Group::novice}};
  data.trials = {trial("S02", study::Platform::manual, 1, false, 40.125, {0, 0, 0, 0, 1, 0}),
                 trial("N01", study::Platform::humanoid, 3, true, 0.1, {1, 2, 3, 4, 5, 6}),
                 trial("N01", study::Platform::humanoid, 1, true, 61.5),
                 trial("S02", study::Platform::dvrk, 1, true, 1e-9)};
  data.questionnaires = {{"N01", study::Platform::humanoid, {1, 10, 2.5, 3.25, 9.999999999999998}}};
  return data;
}

}  // namespace

TEST_F(StudyDatabaseTest, CreatesAFreshFileInWalModeWithTheSchemaVersion) {
  {
    auto db = open();
    EXPECT_EQ(db.schema_version(), study::kSchemaVersion);
    EXPECT_EQ(db.file(), file());
  }
  EXPECT_EQ(header_byte(18), 2) << "file format write version 2 is WAL";
  EXPECT_EQ(header_byte(19), 2) << "file format read version 2 is WAL";
  EXPECT_EQ(header_u32(60), 1U) << "user_version";
  EXPECT_EQ(header_u32(68), 0x4C415053U) << "application_id 'LAPS'";
  auto again = study::StudyDatabase::open(file());
  ASSERT_TRUE(again.has_value()) << again.error().message;
  EXPECT_EQ(again->schema_version(), 1);
}

TEST_F(StudyDatabaseTest, RefusesANewerSchemaVersion) {
  { auto db = open(); }
  {
    std::fstream patch(file(), std::ios::binary | std::ios::in | std::ios::out);
    patch.seekp(60);
    const char version[4] = {0, 0, 0, 2};
    patch.write(version, 4);
  }
  auto db = study::StudyDatabase::open(file());
  ASSERT_FALSE(db.has_value());
  EXPECT_EQ(db.error().message, "study database " + file().string() +
                                    ": schema version 2 is newer than this build's 1 (use a "
                                    "newer LapSurgie)");
}

TEST_F(StudyDatabaseTest, RefusesAFileThatIsNotAnSqliteDatabase) {
  std::ofstream(file()) << "participant,group\nthis is a CSV file, not a database\n";
  auto db = study::StudyDatabase::open(file());
  ASSERT_FALSE(db.has_value());
  EXPECT_NE(db.error().message.find("study database " + file().string()), std::string::npos)
      << db.error().message;
  EXPECT_NE(db.error().message.find("not a database"), std::string::npos) << db.error().message;
}

TEST_F(StudyDatabaseTest, RefusesAMissingDirectory) {
  auto db = study::StudyDatabase::open(directory_ / "no-such-dir" / "study.sqlite");
  ASSERT_FALSE(db.has_value());
  EXPECT_NE(db.error().message.find("no-such-dir/study.sqlite: cannot open"), std::string::npos)
      << db.error().message;
}

TEST_F(StudyDatabaseTest, EnsureStudyCreatesOnceAndKeepsItsSettings) {
  auto db = open();
  auto first = db.ensure_study({"pilot", 7, 1, 4});
  ASSERT_TRUE(first.has_value()) << first.error().message;
  auto second = db.ensure_study({"pilot", 9, 2, 8});
  ASSERT_TRUE(second.has_value()) << second.error().message;
  EXPECT_EQ(first->id, second->id);
  EXPECT_EQ(second->settings.seed, 7U);
  EXPECT_EQ(second->settings.training_trials, 1);
  EXPECT_EQ(second->settings.official_trials, 4);
  auto other = db.ensure_study({});
  ASSERT_TRUE(other.has_value());
  EXPECT_EQ(other->settings.name, "peg-transfer");
  EXPECT_NE(other->id, first->id);
  auto all = db.studies();
  ASSERT_TRUE(all.has_value());
  EXPECT_EQ(all->size(), 2U);
  auto bad = db.ensure_study({"x", 1, -1, 8});
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("training_trials must be >= 0"), std::string::npos);
  EXPECT_FALSE(db.ensure_study({"", 1, 2, 8}).has_value());
}

TEST_F(StudyDatabaseTest, KeepsEverythingAcrossReopeningInInsertionOrder) {
  const auto data = sample();
  std::int64_t id = 0;
  {
    auto db = open();
    id = db.ensure_study({}).value().id;
    for (const auto& p : data.participants) ASSERT_TRUE(db.add_participant(id, p).has_value());
    for (const auto& t : data.trials) {
      auto ok = db.record_trial(id, t);
      ASSERT_TRUE(ok.has_value()) << ok.error().message;
    }
    ASSERT_TRUE(db.record_questionnaire(id, data.questionnaires[0]).has_value());
  }
  auto db = open();
  auto loaded = db.load(id);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  expect_same(*loaded, data);
  auto participants = db.participants(id);
  ASSERT_TRUE(participants.has_value());
  EXPECT_EQ(participants->size(), 2U);
  // Another study in the same file sees none of it.
  auto other = db.ensure_study({"other", 1, 2, 8}).value().id;
  EXPECT_TRUE(db.load(other).value().trials.empty());
}

TEST_F(StudyDatabaseTest, RecordTrialReplacesTheSameTrialInPlace) {
  auto db = open();
  const auto id = db.ensure_study({}).value().id;
  ASSERT_TRUE(db.add_participant(id, {"N01", study::Group::novice}).has_value());
  ASSERT_TRUE(db.record_trial(id, trial("N01", study::Platform::dvrk, 1, true, 50.0)).has_value());
  ASSERT_TRUE(db.record_trial(id, trial("N01", study::Platform::dvrk, 2, true, 55.0)).has_value());
  ASSERT_TRUE(db.record_trial(id, trial("N01", study::Platform::dvrk, 1, false, 30.0)).has_value());
  ASSERT_TRUE(
      db.record_trial(id, trial("N01", study::Platform::dvrk, 1, true, 48.5, {0, 1, 0, 0, 0, 0}))
          .has_value());
  const auto trials = db.load(id).value().trials;
  ASSERT_EQ(trials.size(), 3U);
  EXPECT_EQ(trials[0].time_s, 48.5);
  EXPECT_EQ(trials[0].errors[1], 1);
  EXPECT_EQ(trials[1].time_s, 55.0);
  EXPECT_FALSE(trials[2].official);
}

TEST_F(StudyDatabaseTest, RefusesATrialOfAnUnknownParticipantOrWithBadValues) {
  auto db = open();
  const auto id = db.ensure_study({}).value().id;
  ASSERT_TRUE(db.add_participant(id, {"N01", study::Group::novice}).has_value());
  auto unknown = db.record_trial(id, trial("X9", study::Platform::humanoid, 1, true, 5.0));
  ASSERT_FALSE(unknown.has_value());
  EXPECT_EQ(unknown.error().message,
            "study database " + file().string() +
                ": participant 'X9' Humanoid official trial 1: the participant is not in the "
                "study (add it first)");
  auto zero = db.record_trial(id, trial("N01", study::Platform::humanoid, 1, true, 0.0));
  ASSERT_FALSE(zero.has_value());
  EXPECT_NE(zero.error().message.find("time_s must be a finite number > 0"), std::string::npos);
  EXPECT_FALSE(db.record_trial(id, trial("N01", study::Platform::humanoid, 1, true, NAN)).has_value());
  EXPECT_FALSE(
      db.record_trial(id, trial("N01", study::Platform::humanoid, 1, true, INFINITY)).has_value());
  auto number = db.record_trial(id, trial("N01", study::Platform::humanoid, 0, true, 1.0));
  ASSERT_FALSE(number.has_value());
  EXPECT_NE(number.error().message.find("the trial number must be >= 1"), std::string::npos);
  auto count = db.record_trial(id, trial("N01", study::Platform::humanoid, 1, true, 1.0,
                                         {0, 0, 0, -1, 0, 0}));
  ASSERT_FALSE(count.has_value());
  EXPECT_NE(count.error().message.find("drop must be an integer >= 0 (got -1)"), std::string::npos);
  EXPECT_TRUE(db.load(id).value().trials.empty());
}

TEST_F(StudyDatabaseTest, RefusesABadQuestionnaire) {
  auto db = open();
  const auto id = db.ensure_study({}).value().id;
  ASSERT_TRUE(db.add_participant(id, {"N01", study::Group::novice}).has_value());
  auto low = db.record_questionnaire(id, {"N01", study::Platform::manual, {5, 5, 0.5, 5, 5}});
  ASSERT_FALSE(low.has_value());
  EXPECT_NE(low.error().message.find("accuracy must be a finite number in [1, 10] (got 0.5"),
            std::string::npos)
      << low.error().message;
  auto unknown = db.record_questionnaire(id, {"N02", study::Platform::manual, {5, 5, 5, 5, 5}});
  ASSERT_FALSE(unknown.has_value());
  EXPECT_NE(unknown.error().message.find("participant 'N02' Manual: the participant is not in"),
            std::string::npos);
  ASSERT_TRUE(db.record_questionnaire(id, {"N01", study::Platform::manual, {5, 5, 5, 5, 5}}));
  ASSERT_TRUE(db.record_questionnaire(id, {"N01", study::Platform::manual, {6, 5, 5, 5, 5}}));
  const auto loaded = db.load(id).value().questionnaires;
  ASSERT_EQ(loaded.size(), 1U);
  EXPECT_EQ(loaded[0].scores[0], 6.0);
}

TEST_F(StudyDatabaseTest, RefusesABadCodeOrASecondGroup) {
  auto db = open();
  const auto id = db.ensure_study({}).value().id;
  auto empty = db.add_participant(id, {"", study::Group::novice});
  ASSERT_FALSE(empty.has_value());
  EXPECT_NE(empty.error().message.find("participant code '' must match [A-Za-z0-9_-]{1,32}"),
            std::string::npos);
  EXPECT_FALSE(db.add_participant(id, {"Jane Doe", study::Group::novice}).has_value());
  EXPECT_FALSE(db.add_participant(id, {std::string(33, 'x'), study::Group::novice}).has_value());
  ASSERT_TRUE(db.add_participant(id, {"S01", study::Group::surgeon}).has_value());
  ASSERT_TRUE(db.add_participant(id, {"S01", study::Group::surgeon}).has_value());
  auto twice = db.add_participant(id, {"S01", study::Group::novice});
  ASSERT_FALSE(twice.has_value());
  EXPECT_NE(twice.error().message.find("participant 'S01' is surgeon in the study, not novice"),
            std::string::npos);
  EXPECT_EQ(db.participants(id).value().size(), 1U);
}

TEST_F(StudyDatabaseTest, ImportIsAllOrNothing) {
  auto db = open();
  const auto id = db.ensure_study({}).value().id;
  const auto data = sample();
  ASSERT_TRUE(db.import(id, data).has_value());
  expect_same(db.load(id).value(), data);

  // A new participant and trial, then a trial already in the study: none of it stays.
  study::StudyData again;
  again.participants = {{"N03", study::Group::novice}};
  again.trials = {trial("N03", study::Platform::manual, 1, true, 20.0), data.trials[1]};
  auto refused = db.import(id, again);
  ASSERT_FALSE(refused.has_value());
  EXPECT_NE(refused.error().message.find(
                ": nothing imported: participant 'N01' Humanoid official trial 3: already in "
                "the study"),
            std::string::npos)
      << refused.error().message;
  expect_same(db.load(id).value(), data);

  // Good trials with a questionnaire of an unknown participant: nothing either.
  study::StudyData tlx_bad;
  tlx_bad.participants = {{"N04", study::Group::novice}};
  tlx_bad.trials = {trial("N04", study::Platform::manual, 1, true, 20.0)};
  tlx_bad.questionnaires = {{"N05", study::Platform::manual, {5, 5, 5, 5, 5}}};
  ASSERT_FALSE(db.import(id, tlx_bad).has_value());
  // A participant whose group differs from the stored one: nothing.
  study::StudyData group_bad;
  group_bad.participants = {{"N06", study::Group::novice}, {"S02", study::Group::novice}};
  auto group = db.import(id, group_bad);
  ASSERT_FALSE(group.has_value());
  EXPECT_NE(group.error().message.find("participant 'S02' is surgeon in the study, not novice"),
            std::string::npos);
  expect_same(db.load(id).value(), data);
}

TEST_F(StudyDatabaseTest, PlatformOrderIsStoredAndDeterministic) {
  auto db = open();
  const auto id = db.ensure_study({"ordered", 42, 2, 8}).value().id;
  std::set<std::array<study::Platform, 3>> seen;
  for (int n = 1; n <= 14; ++n) {
    const std::string code = "N" + std::to_string(n);
    ASSERT_TRUE(db.add_participant(id, {code, study::Group::novice}).has_value());
    auto stored = db.platform_order(id, code);
    ASSERT_TRUE(stored.has_value()) << stored.error().message;
    EXPECT_EQ(*stored, study::randomised_platform_order(42, code));
    std::set<study::Platform> distinct(stored->begin(), stored->end());
    EXPECT_EQ(distinct.size(), 3U);
    seen.insert(*stored);
  }
  EXPECT_GE(seen.size(), 4U) << "14 participants should see most of the 6 orders";
  EXPECT_FALSE(db.platform_order(id, "nobody").has_value());
}

TEST(StudyDatabase, PlatformOrderFollowsTheDocumentedAlgorithm) {
  // docs/study.md: FNV-1a 64 of the code's bytes, XOR the seed, std::mt19937_64,
  // Fisher–Yates from the last place down with j = output mod (i + 1).
  auto fnv1a = [](const std::string& text) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
    return h;
  };
  EXPECT_EQ(fnv1a(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cULL);  // the published FNV-1a 64 test vector
  std::mt19937_64 reference;                     // the standard fixes its 10000th output
  reference.discard(9999);
  EXPECT_EQ(reference(), 9981545732273789042ULL);
  for (std::uint64_t seed : {0ULL, 1ULL, 42ULL, 0xffffffffffffffffULL}) {
    for (const std::string code : {"N01", "S14", "a", "participant_32-chars-long_abcdef"}) {
      std::mt19937_64 g(seed ^ fnv1a(code));
      std::array<study::Platform, 3> order{study::Platform::humanoid, study::Platform::dvrk,
                                           study::Platform::manual};
      const std::size_t j2 = g() % 3;
      std::swap(order[2], order[j2]);
      const std::size_t j1 = g() % 2;
      std::swap(order[1], order[j1]);
      EXPECT_EQ(study::randomised_platform_order(seed, code), order) << seed << " " << code;
    }
  }
}
