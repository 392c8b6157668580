// The study's vocabulary, statistics and report (docs/study.md, "Statistics
// and the report") on small data sets whose figures are derived by hand in
// the comments; one p-value is SciPy's, written once as a literal.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "lapsurgie/study/study_statistics.hpp"
#include "lapsurgie/study/study_types.hpp"

namespace lapsurgie::study {
namespace {

// Two-sided p of Student's t with one degree of freedom (the Cauchy law):
// p = 1 − (2/π)·atan(|t|), exact, so the df = 1 cases below need no table.
double cauchy_p(double t) { return 1.0 - 2.0 / std::numbers::pi * std::atan(std::fabs(t)); }

ErrorCounts counts(int failed_pickup, int stretch_pegs, int stretch_handoff, int drop,
                   int collision, int straw) {
  return {failed_pickup, stretch_pegs, stretch_handoff, drop, collision, straw};
}

Trial trial(const std::string& who, Platform platform, int number, bool official, double time_s,
            ErrorCounts errors) {
  return Trial{who, platform, number, official, time_s, errors};
}

// N01, N02 novices on both Humanoid and dVRK; N03 novice on Humanoid only
// (no pair); S01 surgeon on Humanoid only. Training trials carry absurd
// values so that counting one of them moves every figure.
StudyData small_study() {
  StudyData data;
  data.participants = {{"N02", Group::novice}, {"N01", Group::novice},
                       {"N03", Group::novice}, {"S01", Group::surgeon}};
  const auto h = Platform::humanoid;
  const auto d = Platform::dvrk;
  data.trials = {
      trial("N01", h, 1, false, 999.0, counts(0, 0, 0, 10, 0, 0)),  // training
      trial("N01", h, 1, true, 100.0, counts(1, 0, 0, 0, 0, 0)),    // error 2
      trial("N01", h, 2, true, 120.0, counts(0, 0, 0, 0, 2, 0)),    // error 6
      trial("N01", d, 1, true, 80.0, counts(0, 0, 0, 0, 0, 0)),     // error 0
      trial("N01", d, 2, true, 90.0, counts(0, 0, 1, 0, 0, 0)),     // error 4
      trial("N02", d, 1, false, 999.0, counts(9, 9, 9, 9, 9, 9)),   // training
      trial("N02", h, 1, true, 110.0, counts(0, 0, 0, 0, 0, 1)),    // error 3
      trial("N02", h, 2, true, 130.0, counts(1, 1, 0, 0, 0, 0)),    // error 4
      trial("N02", d, 1, true, 70.0, counts(0, 0, 0, 0, 0, 0)),     // error 0
      trial("N02", d, 2, true, 100.0, counts(0, 0, 0, 0, 0, 0)),    // error 0
      trial("N03", h, 1, true, 140.0, counts(0, 0, 0, 1, 0, 0)),    // error 5
      trial("S01", h, 1, true, 60.0, counts(0, 0, 0, 0, 0, 0)),     // error 0
  };
  data.questionnaires = {
      {"N01", h, {5, 6, 7, 8, 9}},
      {"N02", h, {7, 6, 5, 4, 3}},
      {"N01", d, {2, 3, 4, 5, 6}},
  };
  return data;
}

TEST(StudyTypes, KeysParseBackAndLabelsAreThePapers) {
  for (const Group g : kGroups) EXPECT_EQ(parse_group(key(g)), g);
  for (const Platform p : kPlatforms) EXPECT_EQ(parse_platform(key(p)), p);
  for (const ErrorType e : kErrorTypes) EXPECT_EQ(parse_error_type(key(e)), e);
  for (const TlxItem i : kTlxItems) EXPECT_EQ(parse_tlx_item(key(i)), i);
  EXPECT_EQ(key(Platform::dvrk), "dVRK");
  EXPECT_EQ(key(Platform::humanoid), "Humanoid");
  EXPECT_EQ(parse_platform("dvrk"), std::nullopt);  // case-sensitive
  EXPECT_EQ(parse_group(" novice"), std::nullopt);
  EXPECT_EQ(parse_error_type(""), std::nullopt);
  EXPECT_EQ(label(ErrorType::collision), "Collision with pegs, ground or the other tool");
  EXPECT_EQ(label(ErrorType::stretch_handoff), "Stretch ring during hand-off");
  EXPECT_EQ(label(TlxItem::accuracy), "Motion accuracy");
  EXPECT_EQ(label(TlxItem::overall), "Overall performance");
}

TEST(StudyTypes, WeightsAreTableOneAndWeightedErrorSums) {
  EXPECT_EQ(weight(ErrorType::failed_pickup), 2);
  EXPECT_EQ(weight(ErrorType::stretch_pegs), 2);
  EXPECT_EQ(weight(ErrorType::stretch_handoff), 4);
  EXPECT_EQ(weight(ErrorType::drop), 5);
  EXPECT_EQ(weight(ErrorType::collision), 3);
  EXPECT_EQ(weight(ErrorType::straw), 3);
  EXPECT_EQ(weighted_error(counts(0, 0, 0, 0, 0, 0)), 0);
  // 2·1 + 2·2 + 4·3 + 5·4 + 3·5 + 3·6 = 2 + 4 + 12 + 20 + 15 + 18 = 71
  EXPECT_EQ(weighted_error(counts(1, 2, 3, 4, 5, 6)), 71);
}

TEST(StudyMeanSd, SampleSdByHand) {
  // mean 40/8 = 5; Σ(x − 5)² = 9+1+1+1+0+0+4+16 = 32; sd = √(32/7)
  const MeanSd m = mean_sd({2, 4, 4, 4, 5, 5, 7, 9});
  ASSERT_TRUE(m.mean && m.sd);
  EXPECT_DOUBLE_EQ(*m.mean, 5.0);
  EXPECT_DOUBLE_EQ(*m.sd, std::sqrt(32.0 / 7.0));  // not √(32/8) = 2
  EXPECT_EQ(m.n, 8);
}

TEST(StudyMeanSd, FewValuesLeaveFiguresUndefined) {
  const MeanSd none = mean_sd({});
  EXPECT_FALSE(none.mean);
  EXPECT_FALSE(none.sd);
  EXPECT_EQ(none.n, 0);
  const MeanSd one = mean_sd({3.5});
  ASSERT_TRUE(one.mean);
  EXPECT_DOUBLE_EQ(*one.mean, 3.5);
  EXPECT_FALSE(one.sd);
  const MeanSd same = mean_sd({4, 4, 4});
  ASSERT_TRUE(same.sd);
  EXPECT_EQ(*same.sd, 0.0);
}

TEST(StudyPairedT, MatchesScipy) {
  // d = 2,1,0,3,1: mean 1.4, sd √1.3, t = 1.4/(√1.3/√5) = 2.7456, df 4.
  // scipy.stats.ttest_rel([10,12,9,15,11], [8,11,9,12,10]).pvalue (SciPy 1.10.1)
  const auto p = paired_t_test_p({10, 12, 9, 15, 11}, {8, 11, 9, 12, 10});
  ASSERT_TRUE(p);
  EXPECT_NEAR(*p, 0.05160595781117475, 1e-12);
  // Two-sided: swapping the samples gives the same p.
  EXPECT_NEAR(*paired_t_test_p({8, 11, 9, 12, 10}, {10, 12, 9, 15, 11}), *p, 1e-15);
}

TEST(StudyPairedT, OneDegreeOfFreedomIsCauchy) {
  // d = 1, 3: mean 2, sd √2, t = 2/(√2/√2) = 2, df 1.
  const auto p = paired_t_test_p({1, 3}, {0, 0});
  ASSERT_TRUE(p);
  EXPECT_NEAR(*p, cauchy_p(2.0), 1e-12);
}

// scipy.stats.ttest_rel([1, 2, 3], [0, 1, 2]) is t = inf, p = 0.0.
TEST(StudyPairedT, OneAndTheSameNonZeroDifferenceIsPZero) {
  const auto p = paired_t_test_p({1, 2, 3}, {0, 1, 2});  // every d = 1: sd 0
  ASSERT_TRUE(p);
  EXPECT_EQ(*p, 0.0);
}

TEST(StudyPairedT, UndefinedCasesAreNullopt) {
  EXPECT_FALSE(paired_t_test_p({}, {}));
  EXPECT_FALSE(paired_t_test_p({1.0}, {2.0}));                // one pair
  EXPECT_FALSE(paired_t_test_p({1, 2, 3}, {1, 2, 3}));         // every d = 0: t = 0/0
  EXPECT_FALSE(paired_t_test_p({1, 2, 3}, {1, 2}));            // not pairs
  EXPECT_TRUE(paired_t_test_p({1, 2, 3}, {1, 2, 4}));          // one d differs
}

TEST(StudyStatistics, OfficialTrialsOnlyPerGroupAndPlatform) {
  const StudyStatistics s = compute_statistics(small_study());
  ASSERT_EQ(s.groups.size(), 2U);
  const PlatformSummary& nh = s.groups.at(Group::novice).at(Platform::humanoid);
  EXPECT_EQ(nh.trials, 5);
  EXPECT_EQ(nh.participants, 3);
  // errors 2,6,3,4,5: mean 4, Σ(x − 4)² = 4+4+1+0+1 = 10, sd √(10/4)
  EXPECT_DOUBLE_EQ(*nh.error.mean, 4.0);
  EXPECT_DOUBLE_EQ(*nh.error.sd, std::sqrt(2.5));
  // times 100,120,110,130,140: mean 120, Σ = 400+0+100+100+400 = 1000, sd √250
  EXPECT_DOUBLE_EQ(*nh.time_s.mean, 120.0);
  EXPECT_DOUBLE_EQ(*nh.time_s.sd, std::sqrt(250.0));
  const PlatformSummary& nd = s.groups.at(Group::novice).at(Platform::dvrk);
  EXPECT_EQ(nd.trials, 4);
  EXPECT_EQ(nd.participants, 2);
  // errors 0,4,0,0: mean 1, Σ = 1+9+1+1 = 12, sd √(12/3) = 2; times mean 85, sd √(500/3)
  EXPECT_DOUBLE_EQ(*nd.error.mean, 1.0);
  EXPECT_DOUBLE_EQ(*nd.error.sd, 2.0);
  EXPECT_DOUBLE_EQ(*nd.time_s.mean, 85.0);
  EXPECT_DOUBLE_EQ(*nd.time_s.sd, std::sqrt(500.0 / 3.0));
  EXPECT_FALSE(s.groups.at(Group::novice).contains(Platform::manual));
}

TEST(StudyStatistics, PairsOnlyParticipantsWithBothPlatforms) {
  const StudyStatistics s = compute_statistics(small_study());
  const PlatformSummary& nh = s.groups.at(Group::novice).at(Platform::humanoid);
  const PlatformSummary& nd = s.groups.at(Group::novice).at(Platform::dvrk);
  // N03 has no dVRK trial and is left out; no Manual data, so no Manual key.
  ASSERT_EQ(nh.p_error.size(), 1U);
  ASSERT_TRUE(nh.p_error.at(Platform::dvrk));
  // Participant means, Humanoid vs dVRK: N01 4 vs 2, N02 3.5 vs 0 →
  // d = 2, 3.5: mean 2.75, sd 1.5/√2, t = 2.75/0.75 = 11/3, df 1.
  EXPECT_NEAR(*nh.p_error.at(Platform::dvrk), cauchy_p(11.0 / 3.0), 1e-12);
  // Times: N01 110 vs 85, N02 120 vs 85 → d = 25, 35: t = 30/5 = 6, df 1.
  EXPECT_NEAR(*nh.p_time.at(Platform::dvrk), cauchy_p(6.0), 1e-12);
  // The same test seen from the other platform.
  EXPECT_NEAR(*nd.p_error.at(Platform::humanoid), *nh.p_error.at(Platform::dvrk), 1e-15);
  EXPECT_NEAR(*nd.p_time.at(Platform::humanoid), *nh.p_time.at(Platform::dvrk), 1e-15);
}

TEST(StudyStatistics, TooFewPairsGiveNullopt) {
  StudyData data = small_study();
  data.participants.push_back({"S02", Group::surgeon});
  data.trials.push_back(trial("S01", Platform::manual, 1, true, 50.0, counts(0, 0, 0, 0, 0, 0)));
  data.trials.push_back(trial("S02", Platform::manual, 1, true, 55.0, counts(1, 0, 0, 0, 0, 0)));
  const StudyStatistics s = compute_statistics(data);
  const PlatformSummary& sh = s.groups.at(Group::surgeon).at(Platform::humanoid);
  EXPECT_EQ(sh.trials, 1);
  EXPECT_FALSE(sh.error.sd);  // one trial: no SD
  // Only S01 has both Humanoid and Manual: one pair, p undefined but present.
  ASSERT_TRUE(sh.p_error.contains(Platform::manual));
  EXPECT_FALSE(sh.p_error.at(Platform::manual));
  EXPECT_FALSE(sh.p_time.at(Platform::manual));
  // Groups never pair across: novices have no Manual data, so no Manual key.
  EXPECT_FALSE(s.groups.at(Group::novice).at(Platform::humanoid).p_error.contains(
      Platform::manual));
}

TEST(StudyStatistics, ParticipantWithoutGroupIsLeftOut) {
  StudyData data = small_study();
  data.trials.push_back(trial("X99", Platform::humanoid, 1, true, 1.0, counts(5, 5, 5, 5, 5, 5)));
  const StudyStatistics s = compute_statistics(data);
  EXPECT_EQ(s.groups.at(Group::novice).at(Platform::humanoid).trials, 5);
  EXPECT_EQ(s.error_types.at(Platform::humanoid)[0].n, 6);
}

TEST(StudyStatistics, ErrorTypesOverEveryGroupsOfficialTrials) {
  const StudyStatistics s = compute_statistics(small_study());
  ASSERT_EQ(s.error_types.size(), 2U);
  const auto& h = s.error_types.at(Platform::humanoid);
  // Six official Humanoid trials (five novice, one surgeon).
  // failed_pickup 1,0,0,1,0,0: mean 1/3, Σ = 2·(2/3)² + 4·(1/3)² = 4/3, sd √(4/15)
  EXPECT_EQ(h[index_of(ErrorType::failed_pickup)].n, 6);
  EXPECT_DOUBLE_EQ(*h[index_of(ErrorType::failed_pickup)].mean, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(*h[index_of(ErrorType::failed_pickup)].sd, std::sqrt(4.0 / 15.0));
  // collision 0,2,0,0,0,0: mean 1/3, Σ = (5/3)² + 5·(1/3)² = 10/3, sd √(2/3)
  EXPECT_DOUBLE_EQ(*h[index_of(ErrorType::collision)].sd, std::sqrt(2.0 / 3.0));
  // drop: only N03's one (the training trial's ten are not counted): 1/6
  EXPECT_DOUBLE_EQ(*h[index_of(ErrorType::drop)].mean, 1.0 / 6.0);
  const auto& d = s.error_types.at(Platform::dvrk);
  // stretch_handoff 0,1,0,0: mean 0.25, sd √(0.75/3) = 0.5
  EXPECT_DOUBLE_EQ(*d[index_of(ErrorType::stretch_handoff)].mean, 0.25);
  EXPECT_DOUBLE_EQ(*d[index_of(ErrorType::stretch_handoff)].sd, 0.5);
  EXPECT_DOUBLE_EQ(*d[index_of(ErrorType::straw)].mean, 0.0);  // training's 9 not counted
}

TEST(StudyStatistics, QuestionnairesPerPlatform) {
  const StudyStatistics s = compute_statistics(small_study());
  const auto& h = s.tlx.at(Platform::humanoid);
  // mental 5, 7: mean 6, sd √2; physical 6, 6: sd 0
  EXPECT_DOUBLE_EQ(*h[index_of(TlxItem::mental)].mean, 6.0);
  EXPECT_DOUBLE_EQ(*h[index_of(TlxItem::mental)].sd, std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(*h[index_of(TlxItem::physical)].sd, 0.0);
  const auto& d = s.tlx.at(Platform::dvrk);
  EXPECT_DOUBLE_EQ(*d[index_of(TlxItem::overall)].mean, 6.0);
  EXPECT_FALSE(d[index_of(TlxItem::overall)].sd);  // one questionnaire
  EXPECT_FALSE(s.tlx.contains(Platform::manual));
}

TEST(StudyReport, JsonHasTheContractShape) {
  const auto json = nlohmann::ordered_json::parse(report_json(compute_statistics(small_study())));
  std::vector<std::string> top;
  for (const auto& [name, value] : json.items()) top.push_back(name);
  EXPECT_EQ(top, (std::vector<std::string>{"weights", "groups", "error_types", "tlx"}));
  EXPECT_EQ(json["weights"]["stretch_handoff"], 4);
  EXPECT_EQ(json["weights"].size(), 6U);
  const auto& nh = json["groups"]["novice"]["Humanoid"];
  EXPECT_EQ(nh["trials"], 5);
  EXPECT_EQ(nh["participants"], 3);
  EXPECT_DOUBLE_EQ(nh["error"]["mean"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(nh["time_s"]["sd"].get<double>(), std::sqrt(250.0));
  EXPECT_NEAR(nh["p_error"]["dVRK"].get<double>(), cauchy_p(11.0 / 3.0), 1e-12);
  EXPECT_NEAR(nh["p_time"]["dVRK"].get<double>(), cauchy_p(6.0), 1e-12);
  const auto& sh = json["groups"]["surgeon"]["Humanoid"];
  EXPECT_TRUE(sh["error"]["sd"].is_null());
  EXPECT_TRUE(sh["p_error"].is_object() && sh["p_error"].empty());
  EXPECT_FALSE(json["groups"]["novice"].contains("Manual"));
  EXPECT_DOUBLE_EQ(json["error_types"]["dVRK"]["stretch_handoff"]["sd"].get<double>(), 0.5);
  EXPECT_EQ(json["error_types"]["Humanoid"].size(), 6U);
  EXPECT_DOUBLE_EQ(json["tlx"]["Humanoid"]["mental"]["sd"].get<double>(), std::sqrt(2.0));
  EXPECT_TRUE(json["tlx"]["dVRK"]["overall"]["sd"].is_null());
  // Full precision survives the text: 1/3 reads back exactly.
  EXPECT_EQ(json["error_types"]["Humanoid"]["failed_pickup"]["mean"].get<double>(), 1.0 / 3.0);
}

TEST(StudyReport, EmptyStudyStillHasEveryObject) {
  const auto json = nlohmann::ordered_json::parse(report_json(compute_statistics({})));
  EXPECT_TRUE(json["groups"].is_object() && json["groups"].empty());
  EXPECT_TRUE(json["error_types"].is_object() && json["tlx"].is_object());
  EXPECT_NE(report_markdown(compute_statistics({})).find("No official trials"),
            std::string::npos);
}

TEST(StudyReport, CsvOneRowPerFigure) {
  const std::string csv = report_csv(compute_statistics(small_study()));
  EXPECT_EQ(csv.rfind("section,group,platform,other,item,statistic,value\n", 0), 0U);
  const auto has = [&csv](const std::string& line) {
    return csv.find("\n" + line + "\n") != std::string::npos;
  };
  EXPECT_TRUE(has("weights,,,,drop,weight,5"));
  EXPECT_TRUE(has("groups,novice,Humanoid,,,trials,5"));
  EXPECT_TRUE(has("groups,novice,Humanoid,,,error_mean,4"));
  EXPECT_TRUE(has("groups,novice,dVRK,,,time_s_mean,85"));
  EXPECT_TRUE(has("groups,surgeon,Humanoid,,,error_sd,"));  // undefined: empty
  EXPECT_TRUE(has("error_types,,dVRK,,stretch_handoff,sd,0.5"));
  EXPECT_TRUE(has("error_types,,Humanoid,,failed_pickup,mean,0.3333333333333333"));
  EXPECT_TRUE(has("tlx,,dVRK,,overall,sd,"));
  const std::string p_line = "groups,novice,Humanoid,dVRK,,p_error,";
  const auto at = csv.find(p_line);
  ASSERT_NE(at, std::string::npos);
  const double p = std::stod(csv.substr(at + p_line.size()));
  EXPECT_NEAR(p, cauchy_p(11.0 / 3.0), 1e-15);
}

TEST(StudyReport, MarkdownTables) {
  const std::string md = report_markdown(compute_statistics(small_study()));
  // Table II row: 4.00 ± √2.5 = 1.58; 120 ± √250 = 15.81; p 0.1695 → 0.170, 0.1051 → 0.105
  EXPECT_NE(md.find("| Humanoid | 5 | 3 | 4.00 ± 1.58 | 120.00 ± 15.81 | — | 0.170 | — | 0.105 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| Humanoid | 1 | 1 | 0.00 ± — | 60.00 ± — |"), std::string::npos) << md;
  // Table III: dVRK stretch during hand-off 0.25 ± 0.5
  EXPECT_NE(md.find("| Stretch ring during hand-off | 4 | 0.00 ± 0.00 | 0.25 ± 0.50 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| Mental demand | 6.00 ± 1.41 | 2.00 ± — |"), std::string::npos) << md;
}

TEST(StudyReport, MarkdownPValueStyle) {
  StudyStatistics s;
  PlatformSummary& h = s.groups[Group::surgeon][Platform::humanoid];
  s.groups[Group::surgeon][Platform::manual];
  h.p_error[Platform::manual] = 0.0004;
  h.p_time[Platform::manual] = 1.0;
  const std::string md = report_markdown(s);
  EXPECT_NE(md.find("| — | < 0.001 | — | 1.00 |"), std::string::npos) << md;
}

}  // namespace
}  // namespace lapsurgie::study
