#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "chain_fixtures.hpp"
#include "lapsurgie/io/pose_json.hpp"
#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/tools/kin_protocol.hpp"

namespace lapsurgie::tools {
namespace {

using nlohmann::json;

json run(const KinLineProcessor& processor, const std::string& line) {
  const std::string output = processor.process(line);
  EXPECT_EQ(output.find('\n'), std::string::npos) << "one line per input line";
  return json::parse(output);
}

TEST(KinProtocol, ForwardThenInverseRoundTripsThroughJson) {
  const auto& profile = kinematics::shipped_profile();
  const KinLineProcessor fk(KinMode::forward, profile, false);
  const KinLineProcessor ik(KinMode::inverse, profile, true);
  auto engine = test::seeded_engine("KinProtocolRoundTrip", 5);
  for (int i = 0; i < 200; ++i) {
    const test::Configuration c = test::random_configuration(profile, engine, 0.7);
    json input{{"id", i}, {"rcm", {c.base_p_rcm.x(), c.base_p_rcm.y(), c.base_p_rcm.z()}}};
    input["handle"] = io::pose_to_json(c.base_T_h1);
    const json forward = run(fk, input.dump());
    ASSERT_EQ(forward["status"], "ok") << forward.dump();
    EXPECT_EQ(forward["id"], i);
    EXPECT_NEAR(forward["theta1"].get<double>(), c.theta1, 1e-9);
    EXPECT_TRUE(forward["within_limits"].get<bool>());

    const json inverse = run(ik, json{{"rcm", input["rcm"]}, {"tip", forward["tip"]}}.dump());
    ASSERT_EQ(inverse["status"], "ok") << inverse.dump();
    const auto handle = io::read_pose(inverse, "handle");
    ASSERT_TRUE(handle);
    EXPECT_LT((handle->translation() - c.base_T_h1.translation()).norm(), 1e-9);
    EXPECT_TRUE(inverse.contains("solve_ns"));
    EXPECT_EQ(inverse["iterations"], 0);
    for (const char* key : {"ee", "theta1", "theta2", "insertion", "pos_err", "rot_err"}) {
      EXPECT_TRUE(inverse.contains(key)) << key;
    }

    // The same chain given by its wrist pose.
    const json by_ee = run(fk, json{{"rcm", input["rcm"]}, {"ee", forward["ee"]}}.dump());
    EXPECT_NEAR(by_ee["theta2"].get<double>(), c.theta2, 1e-9);
  }
}

TEST(KinProtocol, BadLinesAreInvalidWithAnErrorAndProcessingGoesOn) {
  const KinLineProcessor ik(KinMode::inverse, kinematics::shipped_profile(), false);
  const char* bad_lines[] = {
      "not json",
      "",
      "[1, 2]",
      R"({"rcm":[0,0,0]})",
      R"({"rcm":[0,0,0],"tip":{"p":[0,0,-0.1],"q":[0,0,0,0]}})",
      R"({"rcm":[0,0,0],"tip":{"p":[0,0,-0.1],"q":[0,0,0,2]}})",
      R"({"rcm":[0,0,0],"tip":{"p":["NaN",0,-0.1],"q":[0,0,0,1]}})",
      R"({"rcm":[0,0],"tip":{"p":[0,0,-0.1],"q":[0,0,0,1]}})",
      R"({"rcm":[0,0,0],"tip":{"p":[0,0,0],"q":[0,0,0,1]}})",
      R"({"rcm":[0,0,0],"tip":{"p":[0,0,-0.1],"q":[0,0,0,1]},"seed":{"p":[0,0]}})",
  };
  for (const char* line : bad_lines) {
    const json output = run(ik, line);
    EXPECT_EQ(output["status"], "invalid") << line;
    EXPECT_FALSE(output.value("error", "").empty()) << line;
    EXPECT_FALSE(output.contains("handle")) << line;
  }
  const json good = run(ik, R"({"rcm":[0,0,0],"tip":{"p":[0,0,-0.1],"q":[0,0.7071067811865476,0,0.7071067811865476]},"extra":1})");
  EXPECT_NE(good["status"], "invalid") << good.dump();
}

TEST(KinProtocol, ErrorsNameTheOffendingKey) {
  const KinLineProcessor ik(KinMode::inverse, kinematics::shipped_profile(), false);
  const json output = run(ik, R"({"rcm":[0,0,0],"tip":{"p":[0,0,-0.1],"q":[0,0,0,2]}})");
  EXPECT_NE(output["error"].get<std::string>().find("'tip'"), std::string::npos);
  EXPECT_NE(output["error"].get<std::string>().find("not unit"), std::string::npos);
  const KinLineProcessor fk(KinMode::forward, kinematics::shipped_profile(), false);
  const json both = run(fk, R"({"rcm":[0,0,0]})");
  EXPECT_EQ(both["status"], "invalid");
}

}  // namespace
}  // namespace lapsurgie::tools
