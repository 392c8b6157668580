#include "core_test_paths.hpp"
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/kinematics/inverse_map.hpp"

namespace lapsurgie::kinematics {
namespace {

using nlohmann::json;

json reference_document() {
  return json{{"name", "test"},      {"l12", 0.05}, {"l1", 0.40},
              {"k", 2},              {"theta_max_deg", 45}, {"t_offset", {0, 0, -0.04}},
              {"w_t", 10},           {"w_a", 10},   {"jaw_max_deg", 60}};
}

// The refusal message for a document, which must name file, key and rule.
std::string refusal(const json& document) {
  const auto parsed = parse_profile(document.dump(), "bad.json");
  EXPECT_FALSE(parsed.has_value()) << document.dump();
  return parsed ? std::string() : parsed.error().message;
}

TEST(InstrumentProfile, ShippedFileHasTheReferenceValuesInSiUnits) {
  const auto loaded = load_profile(LAPSURGIE_SHIPPED_PROFILE_FILE);
  ASSERT_TRUE(loaded) << loaded.error().message;
  const InstrumentProfile& p = loaded.value();
  EXPECT_DOUBLE_EQ(p.l12, 0.05);
  EXPECT_DOUBLE_EQ(p.l1, 0.40);
  EXPECT_DOUBLE_EQ(p.k, 2.0);
  EXPECT_DOUBLE_EQ(p.theta_max, M_PI / 4.0);
  EXPECT_EQ(p.t_offset, Eigen::Vector3d(0, 0, -0.04));
  EXPECT_DOUBLE_EQ(p.w_t, 10.0);
  EXPECT_DOUBLE_EQ(p.w_a, 10.0);
  EXPECT_DOUBLE_EQ(p.jaw_max, M_PI / 3.0);
  EXPECT_NE(p.note.find("REFERENCE"), std::string::npos) << "must be marked as reference values";
}

TEST(InstrumentProfile, CompiledInProfileEqualsTheShippedFile) {
  const auto loaded = load_profile(LAPSURGIE_SHIPPED_PROFILE_FILE);
  ASSERT_TRUE(loaded);
  EXPECT_EQ(shipped_profile().name, loaded->name);
  EXPECT_EQ(shipped_profile().l1, loaded->l1);
  EXPECT_EQ(shipped_profile().t_offset, loaded->t_offset);
}

TEST(InstrumentProfile, MissingKeyIsRefusedNamingFileAndKey) {
  for (const char* key : {"name", "l12", "l1", "k", "theta_max_deg", "t_offset", "w_t", "w_a",
                          "jaw_max_deg"}) {
    json document = reference_document();
    document.erase(key);
    const std::string message = refusal(document);
    EXPECT_NE(message.find("bad.json"), std::string::npos) << message;
    EXPECT_NE(message.find(std::string("'") + key + "'"), std::string::npos) << message;
    EXPECT_NE(message.find("missing"), std::string::npos) << message;
  }
}

TEST(InstrumentProfile, WrongTypesAreRefused) {
  json document = reference_document();
  document["l12"] = "0.05";
  EXPECT_NE(refusal(document).find("key 'l12': must be a number"), std::string::npos);
  document = reference_document();
  document["t_offset"] = {0, 0};
  EXPECT_NE(refusal(document).find("key 't_offset'"), std::string::npos);
  document = reference_document();
  document["name"] = 3;
  EXPECT_NE(refusal(document).find("key 'name': must be a string"), std::string::npos);
  document = reference_document();
  document["k"] = true;
  EXPECT_NE(refusal(document).find("key 'k'"), std::string::npos);
}

TEST(InstrumentProfile, NonPositiveLengthsAndWeightsAreRefusedWithTheRule) {
  for (const char* key : {"l12", "l1", "k", "w_t", "w_a"}) {
    for (double value : {0.0, -0.1}) {
      json document = reference_document();
      document[key] = value;
      const std::string message = refusal(document);
      EXPECT_NE(message.find(std::string("key '") + key + "': must be a positive"),
                std::string::npos)
          << message;
    }
  }
  json document = reference_document();
  document["l1"] = 0.04;  // shorter than l12
  EXPECT_NE(refusal(document).find("longer than l12"), std::string::npos);
}

TEST(InstrumentProfile, OutOfRangeAnglesAreRefused) {
  for (double degrees : {0.0, -5.0, 90.0, 120.0}) {
    json document = reference_document();
    document["theta_max_deg"] = degrees;
    EXPECT_NE(refusal(document).find("key 'theta_max_deg': must be an angle in (0, 90)"),
              std::string::npos);
  }
  json document = reference_document();
  document["theta_max_deg"] = 50;  // k θmax = 100° ≥ 90°: the inverse is no longer unique
  EXPECT_NE(refusal(document).find("unique inverse"), std::string::npos);
  for (double degrees : {0.0, 95.0}) {
    document = reference_document();
    document["jaw_max_deg"] = degrees;
    EXPECT_NE(refusal(document).find("key 'jaw_max_deg'"), std::string::npos);
  }
}

TEST(InstrumentProfile, UnknownKeysAndBadJsonAreRefused) {
  json document = reference_document();
  document["l_12"] = 0.05;
  EXPECT_NE(refusal(document).find("key 'l_12': unknown"), std::string::npos);
  const auto parsed = parse_profile("{\"name\": ", "broken.json");
  ASSERT_FALSE(parsed);
  EXPECT_NE(parsed.error().message.find("broken.json: not valid JSON"), std::string::npos);
  const auto missing = load_profile("/nonexistent/profile.json");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/profile.json"), std::string::npos);
}

TEST(InstrumentProfile, SolverRefusesABadProgrammaticProfile) {
  InstrumentProfile profile = shipped_profile();
  profile.l12 = -1.0;
  const InverseMap map(profile);
  const auto result = map.solve(Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.1)),
                                Eigen::Vector3d::Zero());
  EXPECT_EQ(result.status, Status::invalid);
  EXPECT_NE(result.error.find("l12"), std::string::npos) << result.error;
  EXPECT_FALSE(result.has_pose());
}

}  // namespace
}  // namespace lapsurgie::kinematics
