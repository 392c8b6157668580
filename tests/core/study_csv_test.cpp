// The study's CSV files (docs/study.md, "The study database and its files"):
// the header contract, every row rule with its message, and exact round trips.

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "lapsurgie/study/study_csv.hpp"

namespace study = lapsurgie::study;

namespace {

const std::string kTrialsHeader =
    "participant,group,platform,trial,official,time_s,failed_pickup,stretch_pegs,"
    "stretch_handoff,drop,collision,straw\n";
const std::string kTlxHeader = "participant,platform,mental,physical,accuracy,feedback,overall\n";
const std::string kGoodRow = "N01,novice,Humanoid,1,1,61.5,1,0,2,0,3,1\n";

std::string trials_error(const std::string& text) {
  auto parsed = study::parse_trials_csv(text, "trials.csv");
  EXPECT_FALSE(parsed.has_value()) << text;
  return parsed ? std::string() : parsed.error().message;
}

std::string tlx_error(const std::string& text) {
  auto parsed = study::parse_tlx_csv(text, "tlx.csv");
  EXPECT_FALSE(parsed.has_value()) << text;
  return parsed ? std::string() : parsed.error().message;
}

}  // namespace

TEST(StudyCsv, ParsesAGoodTrialsFile) {
  auto parsed = study::parse_trials_csv(kTrialsHeader + kGoodRow +
                                            "S01,surgeon,dVRK,2,0,0.25,0,0,0,1,0,0\n"
                                            "N01,novice,Manual,1,1,100,0,0,0,0,0,0\n",
                                        "trials.csv");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  ASSERT_EQ(parsed->participants.size(), 2U);
  EXPECT_EQ(parsed->participants[0].code, "N01");
  EXPECT_EQ(parsed->participants[0].group, study::Group::novice);
  EXPECT_EQ(parsed->participants[1].group, study::Group::surgeon);
  ASSERT_EQ(parsed->trials.size(), 3U);
  const auto& first = parsed->trials[0];
  EXPECT_EQ(first.platform, study::Platform::humanoid);
  EXPECT_EQ(first.number, 1);
  EXPECT_TRUE(first.official);
  EXPECT_EQ(first.time_s, 61.5);
  EXPECT_EQ(first.errors, (study::ErrorCounts{1, 0, 2, 0, 3, 1}));
  EXPECT_EQ(parsed->trials[1].platform, study::Platform::dvrk);
  EXPECT_FALSE(parsed->trials[1].official);
  EXPECT_EQ(parsed->trials[2].platform, study::Platform::manual);
}

TEST(StudyCsv, AcceptsColumnsInAnyOrderBomCrlfBlankLinesAndQuotes) {
  const std::string text =
      "\xEF\xBB\xBF"
      "straw,collision,drop,stretch_handoff,stretch_pegs,failed_pickup,time_s,official,trial,"
      "platform,group,participant\r\n"
      "\r\n"
      "1,3,0,2,0,1,61.5,1,1,\"Humanoid\",novice,\"N01\"\r\n"
      "\n";
  auto parsed = study::parse_trials_csv(text, "trials.csv");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  ASSERT_EQ(parsed->trials.size(), 1U);
  EXPECT_EQ(parsed->trials[0].participant, "N01");
  EXPECT_EQ(parsed->trials[0].errors, (study::ErrorCounts{1, 0, 2, 0, 3, 1}));
  EXPECT_EQ(parsed->trials[0].time_s, 61.5);
}

// A hand-typed file: spaces and tabs around fields (quoted or not) and a
// line of spaces are not data.
TEST(StudyCsv, IgnoresSpacesAroundFields) {
  const std::string text =
      "participant, group ,platform,trial,official,time_s,failed_pickup,stretch_pegs,"
      "stretch_handoff,drop,collision,straw\n"
      "   \n"
      " N01 ,\tnovice, \"dVRK\" ,2, 1, 61.5 ,0,1,0,0,0,2\n";
  auto parsed = study::parse_trials_csv(text, "trials.csv");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  ASSERT_EQ(parsed->trials.size(), 1U);
  EXPECT_EQ(parsed->trials[0].participant, "N01");
  EXPECT_EQ(parsed->trials[0].platform, study::Platform::dvrk);
  EXPECT_EQ(parsed->trials[0].number, 2);
  EXPECT_EQ(parsed->trials[0].time_s, 61.5);
  EXPECT_EQ(parsed->trials[0].errors, (study::ErrorCounts{0, 1, 0, 0, 0, 2}));
  EXPECT_EQ(parsed->participants.at(0).group, study::Group::novice);
}

TEST(StudyCsv, RefusesAHeaderThatIsNotTheContract) {
  EXPECT_EQ(trials_error(""),
            "trials.csv:1: header: missing (expected participant,group,platform,trial,official,"
            "time_s,failed_pickup,stretch_pegs,stretch_handoff,drop,collision,straw)");
  EXPECT_NE(trials_error("participant,group\n").find("trials.csv:1: header: column 'platform' missing"),
            std::string::npos);
  EXPECT_NE(trials_error("Participant" + kTrialsHeader.substr(11))
                .find("trials.csv:1: header: unknown column 'Participant'"),
            std::string::npos);
  EXPECT_EQ(trials_error("participant,participant\n"),
            "trials.csv:1: header: column 'participant' appears twice");
  EXPECT_NE(tlx_error("participant,platform,mental,physical,accuracy,feedback\n")
                .find("tlx.csv:1: header: column 'overall' missing"),
            std::string::npos);
}

TEST(StudyCsv, RefusesEachTrialsRuleWithLineColumnRuleAndText) {
  struct Case {
    std::string row;
    std::string message;
  };
  const std::vector<Case> cases{
      {"N 1,novice,Humanoid,1,1,61.5,0,0,0,0,0,0",
       "column 'participant': must match [A-Za-z0-9_-]{1,32} (got 'N 1')"},
      {",novice,Humanoid,1,1,61.5,0,0,0,0,0,0",
       "column 'participant': must match [A-Za-z0-9_-]{1,32} (got '')"},
      {std::string(33, 'a') + ",novice,Humanoid,1,1,61.5,0,0,0,0,0,0",
       "column 'participant': must match [A-Za-z0-9_-]{1,32} (got '" + std::string(33, 'a') + "')"},
      {"N01,Novice,Humanoid,1,1,61.5,0,0,0,0,0,0",
       "column 'group': must be novice or surgeon (got 'Novice')"},
      {"N01,novice,dvrk,1,1,61.5,0,0,0,0,0,0",
       "column 'platform': must be Humanoid, dVRK or Manual (got 'dvrk')"},
      {"N01,novice,Humanoid,0,1,61.5,0,0,0,0,0,0", "column 'trial': must be an integer >= 1 (got '0')"},
      {"N01,novice,Humanoid,1.5,1,61.5,0,0,0,0,0,0",
       "column 'trial': must be an integer >= 1 (got '1.5')"},
      {"N01,novice,Humanoid,1,yes,61.5,0,0,0,0,0,0", "column 'official': must be 0 or 1 (got 'yes')"},
      {"N01,novice,Humanoid,1,1,0,0,0,0,0,0,0",
       "column 'time_s': must be a finite number > 0 (seconds) (got '0')"},
      {"N01,novice,Humanoid,1,1,-3,0,0,0,0,0,0",
       "column 'time_s': must be a finite number > 0 (seconds) (got '-3')"},
      {"N01,novice,Humanoid,1,1,inf,0,0,0,0,0,0",
       "column 'time_s': must be a finite number > 0 (seconds) (got 'inf')"},
      {"N01,novice,Humanoid,1,1,nan,0,0,0,0,0,0",
       "column 'time_s': must be a finite number > 0 (seconds) (got 'nan')"},
      {"N01,novice,Humanoid,1,1, 6 1.5,0,0,0,0,0,0",
       "column 'time_s': must be a finite number > 0 (seconds) (got '6 1.5')"},
      {"N01,novice,Humanoid,1,1,61.5,-1,0,0,0,0,0",
       "column 'failed_pickup': must be an integer >= 0 (got '-1')"},
      {"N01,novice,Humanoid,1,1,61.5,0,x,0,0,0,0",
       "column 'stretch_pegs': must be an integer >= 0 (got 'x')"},
      {"N01,novice,Humanoid,1,1,61.5,0,0,0.5,0,0,0",
       "column 'stretch_handoff': must be an integer >= 0 (got '0.5')"},
      {"N01,novice,Humanoid,1,1,61.5,0,0,0,,0,0", "column 'drop': must be an integer >= 0 (got '')"},
      {"N01,novice,Humanoid,1,1,61.5,0,0,0,0,1e1,0",
       "column 'collision': must be an integer >= 0 (got '1e1')"},
      {"N01,novice,Humanoid,1,1,61.5,0,0,0,0,0,+1", "column 'straw': must be an integer >= 0 (got '+1')"},
      {"N01,surgeon,Manual,1,1,61.5,0,0,0,0,0,0",
       "column 'group': participant 'N01' is novice on line 3, a participant has one group "
       "(got 'surgeon')"},
      {"N01,novice,Humanoid,2,1,70,0,0,0,0,0,0",
       "column 'trial': the same participant, platform, official and trial as line 3 (got '2')"},
      {"N01,novice,Humanoid,1,1,61.5,0,0,0,0,0", "the row has 11 fields, the header 12"},
  };
  for (const auto& c : cases) {
    // Line 3 is a good row; the bad one follows a blank line, so it is line 5.
    const std::string text =
        kTrialsHeader + "\n" + "N01,novice,Humanoid,2,1,50,0,0,0,0,0,0\n\n" + c.row + "\n" + kGoodRow;
    EXPECT_EQ(trials_error(text), "trials.csv:5: " + c.message);
  }
}

TEST(StudyCsv, RefusesEachTlxRuleWithLineColumnRuleAndText) {
  struct Case {
    std::string row;
    std::string message;
  };
  const std::vector<Case> cases{
      {"N!1,Humanoid,5,5,5,5,5", "column 'participant': must match [A-Za-z0-9_-]{1,32} (got 'N!1')"},
      {"N01,manual,5,5,5,5,5", "column 'platform': must be Humanoid, dVRK or Manual (got 'manual')"},
      {"N01,Manual,0.99,5,5,5,5", "column 'mental': must be a finite number in [1, 10] (got '0.99')"},
      {"N01,Manual,5,10.5,5,5,5", "column 'physical': must be a finite number in [1, 10] (got '10.5')"},
      {"N01,Manual,5,5,nan,5,5", "column 'accuracy': must be a finite number in [1, 10] (got 'nan')"},
      {"N01,Manual,5,5,5,,5", "column 'feedback': must be a finite number in [1, 10] (got '')"},
      {"N01,Manual,5,5,5,5,five", "column 'overall': must be a finite number in [1, 10] (got 'five')"},
      {"N01,Humanoid,1,1,1,1,1", "column 'platform': the same participant and platform as line 2 "
                                 "(got 'Humanoid')"},
      {"N01,Manual,5,5,5,5,5,5", "the row has 8 fields, the header 7"},
  };
  for (const auto& c : cases) {
    const std::string text = kTlxHeader + "N01,Humanoid,1,10,5.5,7,3\n" + c.row + "\n";
    EXPECT_EQ(tlx_error(text), "tlx.csv:3: " + c.message);
  }
}

TEST(StudyCsv, RefusesBrokenQuotes) {
  EXPECT_EQ(trials_error(kTrialsHeader + "N0\"1,novice,Humanoid,1,1,61.5,0,0,0,0,0,0\n"),
            "trials.csv:2: a quote inside an unquoted field (RFC 4180 quotes a whole field)");
  EXPECT_EQ(trials_error(kTrialsHeader + "\"N01\"x,novice,Humanoid,1,1,61.5,0,0,0,0,0,0\n"),
            "trials.csv:2: text after a closing quote (RFC 4180 quotes a whole field)");
  EXPECT_EQ(trials_error(kTrialsHeader + "\"N01,novice,Humanoid,1,1,61.5,0,0,0,0,0,0\n"),
            "trials.csv:2: a quoted field is never closed");
}

TEST(StudyCsv, AQuotedLineBreakIsReadAndRefusedOnTheLineItStarts) {
  // No column admits a line break, so the row is refused, on the line where it starts.
  const std::string text = kTrialsHeader + "N01,novice,Humanoid,1,1,61.5,0,0,0,0,0,0\n" +
                           "\"N\n01\",novice,Humanoid,1,1,61.5,0,0,0,0,0,0\n";
  EXPECT_EQ(trials_error(text),
            "trials.csv:3: column 'participant': must match [A-Za-z0-9_-]{1,32} (got 'N\n01')");
  const std::string tlx = kTlxHeader + "N01,\"Hum\nanoid\",5,5,5,5,5\n";
  EXPECT_EQ(tlx_error(tlx),
            "tlx.csv:2: column 'platform': must be Humanoid, dVRK or Manual (got 'Hum\nanoid')");
}

TEST(StudyCsv, WritesTheCanonicalFile) {
  study::StudyData data;
  data.participants = {{"N01", study::Group::novice}, {"S01", study::Group::surgeon}};
  data.trials.push_back({"S01", study::Platform::dvrk, 2, false, 0.1, {0, 0, 0, 1, 0, 0}});
  data.trials.push_back({"N01", study::Platform::humanoid, 1, true, 61.5, {1, 0, 2, 0, 3, 1}});
  data.questionnaires.push_back({"N01", study::Platform::manual, {1, 10, 5.5, 7.25, 3}});
  EXPECT_EQ(study::write_trials_csv(data), kTrialsHeader +
                                               "S01,surgeon,dVRK,2,0,0.1,0,0,0,1,0,0\n"
                                               "N01,novice,Humanoid,1,1,61.5,1,0,2,0,3,1\n");
  EXPECT_EQ(study::write_tlx_csv(data), kTlxHeader + "N01,Manual,1,10,5.5,7.25,3\n");
}

TEST(StudyCsv, WriteThenParseIsExactForRandomValues) {
  const std::uint64_t seed = 20261224;
  std::printf("StudyCsv round trip seed %llu\n", static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> time(1e-3, 600.0);
  std::uniform_real_distribution<double> score(1.0, 10.0);
  std::uniform_int_distribution<int> count(0, 9);
  study::StudyData data;
  for (int p = 0; p < 6; ++p) {
    const std::string code = (p % 2 == 0 ? "N" : "S") + std::to_string(p);
    data.participants.push_back({code, p % 2 == 0 ? study::Group::novice : study::Group::surgeon});
    for (auto platform : study::kPlatforms) {
      for (int n = 1; n <= 10; ++n) {
        study::Trial trial{code, platform, n <= 2 ? n : n - 2, n > 2, time(rng), {}};
        for (auto& c : trial.errors) c = count(rng);
        data.trials.push_back(trial);
      }
      study::Questionnaire q{code, platform, {}};
      for (auto& s : q.scores) s = score(rng);
      data.questionnaires.push_back(q);
    }
  }
  data.questionnaires.back().scores = {1.0, 10.0, 1.0000000000000002, 9.999999999999998, 5.0};
  data.trials.back().time_s = 4.9406564584124654e-324;  // the smallest positive double
  auto trials = study::parse_trials_csv(study::write_trials_csv(data), "written.csv");
  ASSERT_TRUE(trials.has_value()) << trials.error().message;
  auto tlx = study::parse_tlx_csv(study::write_tlx_csv(data), "written_tlx.csv");
  ASSERT_TRUE(tlx.has_value()) << tlx.error().message;
  ASSERT_EQ(trials->participants.size(), data.participants.size());
  for (std::size_t i = 0; i < data.participants.size(); ++i) {
    EXPECT_EQ(trials->participants[i].code, data.participants[i].code);
    EXPECT_EQ(trials->participants[i].group, data.participants[i].group);
  }
  ASSERT_EQ(trials->trials.size(), data.trials.size());
  for (std::size_t i = 0; i < data.trials.size(); ++i) {
    const auto& a = trials->trials[i];
    const auto& b = data.trials[i];
    EXPECT_EQ(a.participant, b.participant);
    EXPECT_EQ(a.platform, b.platform);
    EXPECT_EQ(a.number, b.number);
    EXPECT_EQ(a.official, b.official);
    EXPECT_EQ(a.time_s, b.time_s) << "row " << i;  // bit-exact, not near
    EXPECT_EQ(a.errors, b.errors);
  }
  ASSERT_EQ(tlx->size(), data.questionnaires.size());
  for (std::size_t i = 0; i < data.questionnaires.size(); ++i) {
    EXPECT_EQ((*tlx)[i].participant, data.questionnaires[i].participant);
    EXPECT_EQ((*tlx)[i].platform, data.questionnaires[i].platform);
    EXPECT_EQ((*tlx)[i].scores, data.questionnaires[i].scores);
  }
}
