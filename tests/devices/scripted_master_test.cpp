// The scripted master: plays a master script in real time into a sink,
// streams the current poses between lines, and refuses a bad script naming
// the file, the line and the rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "dds_test_support.hpp"
#include "lapsurgie/devices/scripted_master.hpp"

namespace lapsurgie::devices {
namespace {

ScriptedMasterOptions stream_at(double rate_hz) {
  ScriptedMasterOptions options;
  options.stream_rate_hz = rate_hz;
  return options;
}


using teleop::Arm;

struct Recorded {
  std::mutex mutex;
  std::vector<std::pair<Arm, teleop::MasterSample>> samples;
  std::vector<teleop::Pedals> pedals;
  std::vector<std::pair<Arm, bool>> engage;
  int acknowledged = 0;
};

MasterSink recording_sink(Recorded& recorded) {
  MasterSink sink;
  sink.sample = [&recorded](Arm arm, const teleop::MasterSample& sample) {
    const std::lock_guard lock(recorded.mutex);
    recorded.samples.emplace_back(arm, sample);
  };
  sink.pedals = [&recorded](const teleop::Pedals& pedals) {
    const std::lock_guard lock(recorded.mutex);
    recorded.pedals.push_back(pedals);
  };
  sink.engage = [&recorded](Arm arm, bool engage) {
    const std::lock_guard lock(recorded.mutex);
    recorded.engage.emplace_back(arm, engage);
  };
  sink.acknowledge = [&recorded] {
    const std::lock_guard lock(recorded.mutex);
    ++recorded.acknowledged;
  };
  return sink;
}

// The DDS tests' polling wait, with the masters' 10 s.
bool wait_for(const std::function<bool()>& condition) {
  return dds::testing::wait_until(condition, std::chrono::seconds(10));
}

TEST(ScriptedMaster, PlaysEveryLineAndStreamsThePosesBetweenThem) {
  const std::vector<std::string> lines{
      R"({"t":10.0,"operator_present":true})",
      R"({"t":10.0,"arm":"left","pose":{"p":[0.1,0,0],"q":[0,0,0,1]},"gripper":0.2,"engage":true})",
      R"({"t":10.05,"arm":"right","pose":{"p":[-0.1,0,0],"q":[0,0,0,1]}})",
      R"({"t":10.1,"clutch":true,"robot_link":false})",
      R"({"t":10.15,"arm":"left","pose":{"p":[0,0,0],"q":[0,0,0,2]}})",
      R"({"t":10.2,"clutch":false,"acknowledge":true})",
  };
  auto master = make_scripted_master_from_lines("test.jsonl", lines, stream_at(500.0));
  ASSERT_TRUE(master) << master.error().message;
  EXPECT_NE((*master)->describe().find("test.jsonl"), std::string::npos);
  Recorded recorded;
  ASSERT_TRUE((*master)->start(recording_sink(recorded)));
  ASSERT_TRUE(wait_for([&] { return (*master)->finished(); }));
  // After the end the hands rest where they are: the stream goes on.
  std::size_t at_end = 0;
  {
    const std::lock_guard lock(recorded.mutex);
    at_end = recorded.samples.size();
  }
  ASSERT_TRUE(wait_for([&] {
    const std::lock_guard lock(recorded.mutex);
    return recorded.samples.size() > at_end + 10;
  }));
  (*master)->stop();

  const std::lock_guard lock(recorded.mutex);
  ASSERT_EQ(recorded.pedals.size(), 3u);
  EXPECT_TRUE(recorded.pedals[0].operator_present && !recorded.pedals[0].clutch);
  EXPECT_TRUE(recorded.pedals[1].operator_present && recorded.pedals[1].clutch);
  EXPECT_TRUE(recorded.pedals[2].operator_present && !recorded.pedals[2].clutch);
  ASSERT_EQ(recorded.engage.size(), 1u);
  EXPECT_EQ(recorded.engage[0].first, Arm::left);
  EXPECT_EQ(recorded.acknowledged, 1);

  int left = 0, right = 0, unusable = 0;
  std::int64_t last_stamp = 0;
  for (const auto& [arm, sample] : recorded.samples) {
    EXPECT_EQ(sample.t, 0.0) << "the sink stamps loop time";
    EXPECT_GE(sample.stamp_ns, last_stamp) << "source stamps never go back";
    last_stamp = sample.stamp_ns;
    if (!sample.master_T_m.matrix().allFinite()) {
      ++unusable;
      continue;
    }
    (arm == Arm::left ? left : right)++;
    if (arm == Arm::left) EXPECT_EQ(sample.gripper, 0.2);
  }
  EXPECT_EQ(unusable, 1) << "the non-unit pose is sent once, for the supervisor to reject";
  // 0.2 s of script and the rest after it, streamed at 500 Hz: far more
  // samples than the script has lines.
  EXPECT_GT(left, 20);
  EXPECT_GT(right, 10);
  // The stream after the bad sample goes on from the last good left pose.
  const auto last_left = std::find_if(recorded.samples.rbegin(), recorded.samples.rend(),
                                      [](const auto& s) { return s.first == Arm::left; });
  ASSERT_NE(last_left, recorded.samples.rend());
  EXPECT_NEAR(last_left->second.master_T_m.translation().x(), 0.1, 1e-12);
}

TEST(ScriptedMaster, ABadScriptIsRefusedNamingTheFileTheLineAndTheRule) {
  struct Case {
    std::vector<std::string> lines;
    std::string expected;
  };
  const std::vector<Case> cases{
      {{R"({"t":0,"operator_present":true})", R"({"t":1,"arm":"middle"})"}, "bad.jsonl: line 2: key 'arm'"},
      {{R"({"t":1,"clutch":true})", R"({"t":0.5,"clutch":false})"}, "bad.jsonl: line 2: key 't': earlier"},
      {{"", "  "}, "bad.jsonl: no master lines"},
      {{"{"}, "bad.jsonl: line 1: line is not a JSON object"},
  };
  for (const Case& c : cases) {
    auto master = make_scripted_master_from_lines("bad.jsonl", c.lines);
    ASSERT_FALSE(master) << c.expected;
    EXPECT_EQ(master.error().message.rfind(c.expected, 0), 0u) << master.error().message;
  }
  auto missing = make_scripted_master("/nonexistent/master.jsonl");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/master.jsonl"), std::string::npos);
  auto bad_rate = make_scripted_master_from_lines("x", {R"({"t":0})"}, stream_at(0.0));
  ASSERT_FALSE(bad_rate);
  EXPECT_NE(bad_rate.error().message.find("stream rate"), std::string::npos);
}

}  // namespace
}  // namespace lapsurgie::devices

namespace lapsurgie::devices {
namespace {

TEST(ScriptedMaster, RepeatsEveryPeriodAndNeverFinishes) {
  const std::vector<std::string> lines{
      R"({"t":0.0,"arm":"left","pose":{"p":[0.1,0,0],"q":[0,0,0,1]},"engage":true})",
      R"({"t":0.02,"arm":"left","pose":{"p":[0.1,0,0],"q":[0,0,0,1]}})",
  };
  ScriptedMasterOptions options = stream_at(500.0);
  options.repeat_period = 0.05;
  auto master = make_scripted_master_from_lines("loop.jsonl", lines, options);
  ASSERT_TRUE(master) << master.error().message;
  EXPECT_NE((*master)->describe().find("repeating"), std::string::npos);
  Recorded recorded;
  ASSERT_TRUE((*master)->start(recording_sink(recorded)));
  // Each pass replays the engage line: three of them prove two repeats.
  EXPECT_TRUE(wait_for([&] {
    const std::lock_guard lock(recorded.mutex);
    return recorded.engage.size() >= 3;
  }));
  EXPECT_FALSE((*master)->finished());
  (*master)->stop();
}

TEST(ScriptedMaster, RefusesARepeatPeriodShorterThanTheScript) {
  const std::vector<std::string> lines{R"({"t":0.0,"operator_present":true})", R"({"t":1.0,"clutch":true})"};
  ScriptedMasterOptions options = stream_at(500.0);
  options.repeat_period = 0.5;
  auto master = make_scripted_master_from_lines("short.jsonl", lines, options);
  ASSERT_FALSE(master);
  EXPECT_NE(master.error().message.find("repeat period"), std::string::npos) << master.error().message;
}

}  // namespace
}  // namespace lapsurgie::devices
