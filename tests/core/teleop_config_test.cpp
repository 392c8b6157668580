#include "core_test_paths.hpp"
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lapsurgie/io/pose_json.hpp"
#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/teleop/config_file.hpp"

namespace lapsurgie::teleop {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

fs::path resources_dir() { return fs::path(LAPSURGIE_SHIPPED_PROFILE_FILE).parent_path().parent_path(); }
fs::path default_config_file() { return resources_dir() / "config" / "console-default.json"; }
fs::path trainer_box_file() { return resources_dir() / "trainer" / "trainer-box.json"; }

json read_json(const fs::path& file) {
  std::ifstream stream(file);
  EXPECT_TRUE(stream) << file;
  return json::parse(stream);
}

json reference_document() { return read_json(default_config_file()); }

json::json_pointer pointer(const std::string& dotted) {
  std::string text = "/" + dotted;
  for (char& c : text) c = c == '.' ? '/' : c;
  return json::json_pointer(text);
}

// The refusal message for a document; it must name the file.
std::string refusal(const json& document) {
  const auto parsed = parse_config(document.dump(), "bad.json", resources_dir());
  EXPECT_FALSE(parsed.has_value()) << document.dump();
  if (parsed) return {};
  EXPECT_EQ(parsed.error().message.rfind("bad.json: ", 0), 0u) << parsed.error().message;
  return parsed.error().message;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Every key path of the document (objects and leaves), dotted, except the
// optional "note", "dds", "video" and "calibration" (tested on their own).
void key_paths(const json& value, const std::string& prefix, std::vector<std::string>& out) {
  if (!value.is_object()) return;
  for (const auto& item : value.items()) {
    if (prefix.empty() && (item.key() == "note" || item.key() == "dds" || item.key() == "video" ||
                           item.key() == "calibration")) {
      continue;
    }
    const std::string path = prefix.empty() ? item.key() : prefix + "." + item.key();
    out.push_back(path);
    key_paths(item.value(), path, out);
  }
}

std::vector<std::string> all_key_paths() {
  std::vector<std::string> out;
  key_paths(reference_document(), "", out);
  return out;
}

TEST(TeleopConfig, ShippedDefaultParsesAndEqualsTheResourceFile) {
  const auto loaded = load_config(default_config_file());
  ASSERT_TRUE(loaded) << loaded.error().message;
  const TeleopConfig& shipped = default_config();
  EXPECT_EQ(shipped.loop_rate, 500.0);
  EXPECT_EQ(shipped.scale, 0.2);
  EXPECT_FALSE(shipped.absolute_orientation);
  EXPECT_DOUBLE_EQ(shipped.limits.master_staleness, 0.040);
  EXPECT_DOUBLE_EQ(shipped.limits.master_jump, 0.020);
  EXPECT_DOUBLE_EQ(shipped.limits.tip_speed, 0.15);
  EXPECT_NEAR(shipped.limits.tip_angular_speed, 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(shipped.limits.robot_link_deadline, 0.050);
  EXPECT_DOUBLE_EQ(shipped.limits.absolute_orientation_gate, 5.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(shipped.grasper.g_zero, 0.0);
  EXPECT_DOUBLE_EQ(shipped.grasper.g_max, M_PI / 3.0);
  EXPECT_DOUBLE_EQ(shipped.grasper.jaw_rate, 4.0 * M_PI);
  EXPECT_DOUBLE_EQ(shipped.grasper.jaw_rate_slow, 0.2 * M_PI);
  EXPECT_DOUBLE_EQ(shipped.grasper.slow_period, 1.0);
  for (Arm arm : kArms) {
    EXPECT_EQ(shipped.arm(arm).profile_source, "shipped");
    EXPECT_EQ(shipped.arm(arm).profile.name, kinematics::shipped_profile().name);
    EXPECT_EQ(shipped.arm(arm).base_p_rcm, loaded->arm(arm).base_p_rcm);
    EXPECT_TRUE(shipped.arm(arm).base_T_tt_neutral.isApprox(loaded->arm(arm).base_T_tt_neutral, 0));
  }
  EXPECT_TRUE(shipped.base_T_cam.isApprox(loaded->base_T_cam, 0));
  EXPECT_EQ(shipped.view_R_master, loaded->view_R_master);
}

TEST(TeleopConfig, ShippedDefaultMatchesTheTrainerBoxExactly) {
  const json box = read_json(trainer_box_file());
  const json config = reference_document();
  const TeleopConfig& shipped = default_config();
  EXPECT_EQ(box.at("base_T_cam"), config.at("base_T_cam"));
  const auto cam = io::read_pose(box, "base_T_cam");
  ASSERT_TRUE(cam) << cam.error().message;
  EXPECT_TRUE(shipped.base_T_cam.isApprox(cam.value(), 1e-15));
  for (Arm arm : kArms) {
    const std::string name(to_string(arm));
    EXPECT_EQ(box.at("ports").at(name), config.at("arms").at(name).at("rcm")) << name;
    EXPECT_EQ(box.at("neutral_tips").at(name), config.at("arms").at(name).at("neutral_tip")) << name;
    const auto port = io::read_point(box.at("ports"), name);
    const auto tip = io::read_pose(box.at("neutral_tips"), name);
    ASSERT_TRUE(port && tip);
    EXPECT_EQ(shipped.arm(arm).base_p_rcm, port.value());
    EXPECT_TRUE(shipped.arm(arm).base_T_tt_neutral.isApprox(tip.value(), 1e-15));
  }
  EXPECT_EQ(box.at("pegs").size(), 4u);
  EXPECT_EQ(box.at("rings").size(), 2u);
}

TEST(TeleopConfig, NeutralTipsAreBelowTheirPortsAboveThePegsWithSmallAngles) {
  const json box = read_json(trainer_box_file());
  const TeleopConfig& shipped = default_config();
  const double box_top = box.at("box").at("top_center")[2].get<double>();
  EXPECT_NEAR((shipped.arm(Arm::left).base_p_rcm - shipped.arm(Arm::right).base_p_rcm).norm(), 0.12,
              1e-12);
  double peg_top = -1e9;
  Eigen::Vector2d peg_min(1e9, 1e9), peg_max(-1e9, -1e9);
  for (const json& peg : box.at("pegs")) {
    const Eigen::Vector3d base = io::read_point(peg, "base").value();
    peg_top = std::max(peg_top, base.z() + peg.at("height").get<double>());
    peg_min = peg_min.cwiseMin(base.head<2>());
    peg_max = peg_max.cwiseMax(base.head<2>());
  }
  EXPECT_NEAR((peg_max - peg_min).x(), 0.04, 1e-12);
  EXPECT_NEAR((peg_max - peg_min).y(), 0.04, 1e-12);
  for (Arm arm : kArms) {
    const ArmConfig& a = shipped.arm(arm);
    const Eigen::Vector3d tip = a.base_T_tt_neutral.translation();
    EXPECT_NEAR(a.base_p_rcm.z(), box_top, 1e-12) << "ports are on the box top";
    EXPECT_NEAR(a.base_p_rcm.z() - tip.z(), 0.10, 1e-9) << "about 0.1 m below the port";
    EXPECT_GT(tip.z(), peg_top + 0.03) << "above the pegs";
    EXPECT_TRUE((tip.head<2>().array() >= peg_min.array() - 1e-12).all() &&
                (tip.head<2>().array() <= peg_max.array() + 1e-12).all())
        << "over the peg square";
    const auto solved = kinematics::InverseMap(a.profile).solve(a.base_T_tt_neutral, a.base_p_rcm);
    EXPECT_EQ(solved.status, kinematics::Status::ok) << solved.error;
    EXPECT_LT(std::abs(solved.theta1), 1e-6);
    EXPECT_LT(std::abs(solved.theta2), 1e-6);
  }
}

TEST(TeleopConfig, ViewRotationMapsMasterRightToImageRightAndUpToImageUp) {
  // dVRK HRSV: x to the operator's left, y up, z away; camera: x right, y down.
  const Eigen::Matrix3d& view_R_master = default_config().view_R_master;
  EXPECT_TRUE((view_R_master * Eigen::Vector3d(-1, 0, 0)).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE((view_R_master * Eigen::Vector3d(0, 1, 0)).isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_TRUE((view_R_master * Eigen::Vector3d(0, 0, 1)).isApprox(Eigen::Vector3d(0, 0, 1)));
  // The 30° endoscope looks forward and down, 65° below the horizontal, in
  // the base x–z plane; image right is the robot's right (base −y), image up
  // is forward and up (resources/config/README.md, the shipped trainer box).
  const Eigen::Matrix3d& base_R_cam = default_config().base_T_cam.linear();
  const double depression = 65.0 * 3.14159265358979323846 / 180.0;
  EXPECT_TRUE(base_R_cam.col(2).isApprox(Eigen::Vector3d(std::cos(depression), 0, -std::sin(depression)), 1e-12));
  EXPECT_TRUE(base_R_cam.col(0).isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));
  EXPECT_GT(-base_R_cam.col(1).x(), 0.0) << "image up points forward";
  EXPECT_GT(-base_R_cam.col(1).z(), 0.0) << "and up";
}

TEST(TeleopConfig, EveryMissingKeyIsRefusedNamingFileKeyAndRule) {
  for (const std::string& key : all_key_paths()) {
    json document = reference_document();
    const auto p = pointer(key);
    document[p.parent_pointer()].erase(p.back());
    const std::string message = refusal(document);
    EXPECT_TRUE(has(message, "'" + key + "'")) << key << ": " << message;
    EXPECT_TRUE(has(message, "missing")) << message;
  }
  json without_note = reference_document();
  without_note.erase("note");
  EXPECT_TRUE(parse_config(without_note.dump(), "ok.json", resources_dir()));
}

TEST(TeleopConfig, EveryWrongTypeIsRefusedNamingFileKeyAndRule) {
  for (const std::string& key : all_key_paths()) {
    json document = reference_document();
    const bool is_string = document[pointer(key)].is_string();
    document[pointer(key)] = is_string ? json(3) : json("three");
    const std::string message = refusal(document);
    EXPECT_TRUE(has(message, "'" + key + "'")) << key << ": " << message;
    EXPECT_TRUE(has(message, "must be")) << message;
  }
  json document = reference_document();
  document["note"] = 1;
  EXPECT_TRUE(has(refusal(document), "'note': must be a string"));
}

TEST(TeleopConfig, EveryOutOfRangeValueIsRefusedWithItsRange) {
  struct Case {
    const char* key;
    double value;
    const char* rule;
  };
  const std::vector<Case> cases{
      {"loop_rate_hz", 99, "must be in [100, 2000] Hz (got 99)"},
      {"loop_rate_hz", 2001, "[100, 2000] Hz"},
      {"scale", 0.04, "must be in [0.05, 1] (got 0.04)"},
      {"scale", 1.01, "[0.05, 1]"},
      {"limits.master_staleness_ms", 0, "(0, 200] ms"},
      {"limits.master_staleness_ms", 201, "(0, 200] ms (got 201)"},
      {"limits.master_jump_mm", 0, "(0, 100] mm"},
      {"limits.master_jump_mm", 100.5, "(0, 100] mm"},
      {"limits.tip_speed_m_s", 0, "(0, 0.5] m/s"},
      {"limits.tip_speed_m_s", 0.51, "(0, 0.5] m/s"},
      {"limits.tip_angular_speed_deg_s", -1, "(0, 720] deg/s"},
      {"limits.tip_angular_speed_deg_s", 721, "(0, 720] deg/s"},
      {"limits.robot_link_deadline_ms", 0, "(0, 500] ms"},
      {"limits.robot_link_deadline_ms", 501, "(0, 500] ms"},
      {"limits.absolute_orientation_gate_deg", 0, "(0, 30] deg"},
      {"limits.absolute_orientation_gate_deg", 31, "(0, 30] deg"},
      {"limits.gripper_min_deg", -181, "[-180, 180) deg"},
      {"limits.gripper_max_deg", -30, "(-30, 180] deg"},
      {"limits.gripper_max_deg", 181, "(-30, 180] deg"},
      {"grasper.g_zero_deg", -31, "[-30, 95) deg"},
      {"grasper.g_zero_deg", 95, "[-30, 95) deg"},
      {"grasper.g_max_deg", 0, "(0, 95] deg"},
      {"grasper.g_max_deg", 96, "(0, 95] deg"},
      {"grasper.jaw_rate_deg_s", 0, "(0, 3600] deg/s"},
      {"grasper.jaw_rate_deg_s", 3601, "(0, 3600] deg/s"},
      {"grasper.jaw_rate_slow_deg_s", 0, "(0, 720] deg/s"},
      {"grasper.jaw_rate_slow_deg_s", 721, "(0, 720] deg/s"},
      {"grasper.slow_period_s", -0.1, "[0, 5] s"},
      {"grasper.slow_period_s", 5.1, "[0, 5] s"},
  };
  for (const Case& c : cases) {
    json document = reference_document();
    document[pointer(c.key)] = c.value;
    const std::string message = refusal(document);
    EXPECT_TRUE(has(message, std::string("key '") + c.key + "': must be in")) << message;
    EXPECT_TRUE(has(message, c.rule)) << c.key << " = " << c.value << ": " << message;
  }
  json ok = reference_document();
  ok["loop_rate_hz"] = 1000;
  ok["scale"] = 1;
  ok["grasper"]["slow_period_s"] = 0;
  EXPECT_TRUE(parse_config(ok.dump(), "ok.json", resources_dir())) << "closed ends are allowed";
}

TEST(TeleopConfig, UnknownKeysAreRefusedAtEveryLevel) {
  for (const char* key : {"loop_rate", "arms.left.rcm_mm", "arms.middle", "limits.tip_speed",
                          "grasper.g_zero", "base_T_cam.r", "arms.right.neutral_tip.t"}) {
    json document = reference_document();
    document[pointer(key)] = 1;
    const std::string message = refusal(document);
    EXPECT_TRUE(has(message, std::string("key '") + key + "': unknown key (allowed: ")) << message;
  }
}

TEST(TeleopConfig, BadPointsAndQuaternionsAreRefused) {
  json document = reference_document();
  document["arms"]["left"]["rcm"] = {0.35, 0.06};
  EXPECT_EQ(refusal(document),
            "bad.json: key 'arms.left.rcm': must be an array of 3 finite numbers in m");
  document = reference_document();
  document["view_R_master"] = {0, 0, 0.5, 0};
  EXPECT_TRUE(has(refusal(document),
                  "key 'view_R_master': must be a unit quaternion [x, y, z, w], |q| within 1e-06 "
                  "of 1 (got |q| = 0.5)"));
  document = reference_document();
  document["base_T_cam"]["q"] = {0, 0, 1};
  EXPECT_TRUE(has(refusal(document), "key 'base_T_cam.q': must be an array of 4 finite numbers"));
  document = reference_document();
  document["arms"]["right"]["neutral_tip"]["q"] = {0, 0, 0, 0};
  EXPECT_TRUE(has(refusal(document), "key 'arms.right.neutral_tip.q': must be a unit quaternion"));
  document = reference_document();
  document["arms"]["right"]["neutral_tip"]["p"] = {0, "x", 0};
  EXPECT_TRUE(has(refusal(document), "key 'arms.right.neutral_tip.p': must be an array of 3"));
  EXPECT_TRUE(has(refusal(json::array()), "bad.json: the document must be a JSON object"));
  const auto garbage = parse_config("{\"scale\": ", "bad.json", resources_dir());
  ASSERT_FALSE(garbage);
  EXPECT_TRUE(has(garbage.error().message, "bad.json: not valid JSON"));
}

TEST(TeleopConfig, UnreachableOrLimitedNeutralTipIsRefusedWithTheReason) {
  json document = reference_document();
  document["arms"]["left"]["neutral_tip"]["p"] = {0.35, 0.06, -0.55};  // deeper than the shaft
  std::string message = refusal(document);
  EXPECT_TRUE(has(message, "key 'arms.left.neutral_tip': must be reachable")) << message;
  EXPECT_TRUE(has(message, "status ok (got unreachable")) << message;

  document = reference_document();
  // Tip x axis pointing back up the shaft: a wrist bend far past θmax.
  document["arms"]["right"]["neutral_tip"]["q"] = {0, -M_SQRT1_2, 0, M_SQRT1_2};
  message = refusal(document);
  EXPECT_TRUE(has(message, "key 'arms.right.neutral_tip': must be reachable")) << message;
  EXPECT_TRUE(has(message, "(got limited")) << message;
}

TEST(TeleopConfig, BadProfilePathIsRefusedNamingKeyAndFile) {
  json document = reference_document();
  document["arms"]["left"]["profile"] = "no-such-profile.json";
  std::string message = refusal(document);
  EXPECT_TRUE(has(message, "key 'arms.left.profile': must name a valid instrument profile"))
      << message;
  EXPECT_TRUE(has(message, "no-such-profile.json: cannot be opened")) << message;
  document["arms"]["left"]["profile"] = "";
  EXPECT_TRUE(has(refusal(document), "key 'arms.left.profile': must be the word \"shipped\""));
  document["arms"]["left"]["profile"] = "config/console-default.json";  // JSON, not a profile
  message = refusal(document);
  EXPECT_TRUE(has(message, "key 'arms.left.profile'")) << message;
  EXPECT_TRUE(has(message, "console-default.json: key ")) << message;
}

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("lapsurgie-config-test-" + std::to_string(getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_ / "instruments");
  }
  ~TempDir() { fs::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }
  void write(const fs::path& relative, const std::string& text) const {
    std::ofstream(path_ / relative) << text;
  }

 private:
  fs::path path_;
};

TEST(TeleopConfig, ProfilePathsAreRelativeToTheConfigFilesDirectory) {
  const TempDir dir;
  json profile = read_json(LAPSURGIE_SHIPPED_PROFILE_FILE);
  profile["name"] = "copied";
  dir.write("instruments/copy.json", profile.dump());
  json document = reference_document();
  document["arms"]["right"]["profile"] = "instruments/copy.json";
  dir.write("console.json", document.dump(2));

  const auto loaded = load_config(dir.path() / "console.json");
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->arm(Arm::right).profile.name, "copied");
  EXPECT_EQ(loaded->arm(Arm::right).profile_source, (dir.path() / "instruments/copy.json").string());
  EXPECT_EQ(loaded->arm(Arm::left).profile_source, "shipped");

  // Resolved against base_dir, never the working directory.
  const auto elsewhere = parse_config(document.dump(), "console.json", resources_dir());
  ASSERT_FALSE(elsewhere);
  EXPECT_TRUE(has(elsewhere.error().message, "key 'arms.right.profile'"));

  const auto missing = load_config(dir.path() / "absent.json");
  ASSERT_FALSE(missing);
  EXPECT_TRUE(has(missing.error().message, "absent.json: cannot be opened for reading"));
}

TEST(TeleopConfig, TheDdsSectionIsOptionalAndEachNameIsChecked) {
  const TeleopConfig& shipped = default_config();
  EXPECT_EQ(shipped.link.domain_id, 0);
  EXPECT_EQ(shipped.link.topic_prefix, "/lapsurgie");
  EXPECT_EQ(shipped.link.master_names[index_of(Arm::right)], "MTMR");
  json without = reference_document();
  without.erase("dds");
  const auto defaults = parse_config(without.dump(), "ok.json", resources_dir());
  ASSERT_TRUE(defaults) << defaults.error().message;
  EXPECT_EQ(defaults->link.console_namespace, "/console");

  json custom = reference_document();
  custom["dds"] = json{{"domain_id", 42}, {"topic_prefix", "/g1/tools"}, {"master_names", {{"left", "MTML2"}, {"right", "MTMR2"}}}};
  const auto parsed = parse_config(custom.dump(), "ok.json", resources_dir());
  ASSERT_TRUE(parsed) << parsed.error().message;
  EXPECT_EQ(parsed->link.domain_id, 42);
  EXPECT_EQ(parsed->link.topic_prefix, "/g1/tools");
  EXPECT_EQ(parsed->link.master_names[index_of(Arm::left)], "MTML2");
  EXPECT_EQ(parsed->link.arm_names[index_of(Arm::left)], "left");
  EXPECT_EQ(parsed->link.base_frame, "base") << "the default";
  EXPECT_EQ(shipped.link.base_frame, "base");
  custom["dds"] = json{{"base_frame", "pelvis"}};
  const auto pelvis = parse_config(custom.dump(), "ok.json", resources_dir());
  ASSERT_TRUE(pelvis) << pelvis.error().message;
  EXPECT_EQ(pelvis->link.base_frame, "pelvis");

  struct Case {
    json dds;
    const char* key;
    const char* rule;
  };
  const std::vector<Case> cases{
      {json{{"domain_id", 233}}, "'dds.domain_id'", "[0, 232]"},
      {json{{"domain_id", 1.5}}, "'dds.domain_id'", "integer"},
      {json{{"topic_prefix", "lapsurgie"}}, "'dds.topic_prefix'", "ROS namespace"},
      {json{{"topic_prefix", "/a//b"}}, "'dds.topic_prefix'", "ROS namespace"},
      {json{{"topic_prefix", "/lap-surgie"}}, "'dds.topic_prefix'", "ROS namespace"},
      {json{{"console_namespace", "/"}}, "'dds.console_namespace'", "ROS namespace"},
      {json{{"arm_names", {{"left", "1st"}, {"right", "right"}}}}, "'dds.arm_names.left'", "ROS name token"},
      {json{{"arm_names", {{"left", "same"}, {"right", "same"}}}}, "'dds.arm_names'", "must differ"},
      {json{{"master_names", {{"left", "MTML"}}}}, "'dds.master_names.right'", "missing"},
      {json{{"qos", "fast"}}, "'dds.qos'", "unknown key"},
      {json{{"base_frame", "a/b"}}, "'dds.base_frame'", "ROS name token"},
      {json{{"base_frame", ""}}, "'dds.base_frame'", "ROS name token"},
      {json{{"base_frame", 3}}, "'dds.base_frame'", "ROS name token"},
  };
  for (const Case& c : cases) {
    json document = reference_document();
    document["dds"] = c.dds;
    const std::string message = refusal(document);
    EXPECT_TRUE(has(message, c.key) && has(message, c.rule)) << c.dds.dump() << " → " << message;
  }
}

}  // namespace
// The safety keys: optional, SI inside, each refused with its key and rule.
TEST(TeleopConfig, SafetyKeysPedalsAndVideoHoldAreReadAndChecked) {
  json document = reference_document();
  document["pedals"] = "both";
  document["limits"]["tracking_error_mm"] = 12.0;
  document["limits"]["engage_request_timeout_s"] = 1.5;
  document["limits"]["wrist_step_speed_m_s"] = 0.8;
  document["video"]["hold_after_ms"] = 300;
  document["video"]["hold_when_lost"] = false;
  const auto parsed = parse_config(document.dump(), "ok.json", resources_dir());
  ASSERT_TRUE(parsed) << parsed.error().message;
  EXPECT_EQ(parsed->pedals, PedalSource::both);
  EXPECT_DOUBLE_EQ(parsed->limits.tracking_error_position, 0.012);
  EXPECT_DOUBLE_EQ(parsed->limits.engage_request_timeout, 1.5);
  EXPECT_DOUBLE_EQ(parsed->limits.wrist_step_speed, 0.8);
  EXPECT_DOUBLE_EQ(parsed->video.hold_after, 0.3);
  EXPECT_FALSE(parsed->video.hold_when_lost);
  const TeleopConfig& shipped = default_config();
  EXPECT_EQ(shipped.pedals, PedalSource::dvrk);
  EXPECT_TRUE(shipped.video.hold_when_lost);
  EXPECT_DOUBLE_EQ(shipped.video.hold_after, 0.25);

  json bad = reference_document();
  bad["pedals"] = "mouse";
  EXPECT_TRUE(has(refusal(bad), "'pedals': must be \"dvrk\", \"keyboard\" or \"both\""));
  bad = reference_document();
  bad["video"]["hold_after_ms"] = 10;
  EXPECT_TRUE(has(refusal(bad), "video.hold_after_ms")) << refusal(bad);
  bad = reference_document();
  bad["limits"]["tracking_error_mm"] = -1;
  EXPECT_TRUE(has(refusal(bad), "limits.tracking_error_mm")) << refusal(bad);
}

TEST(TeleopConfig, APortTwentyMetresAwayIsRefusedWithItsKeyAndRule) {
  json document = reference_document();
  document["arms"]["left"]["rcm"] = {20.0, 0.0, 0.0};
  const std::string message = refusal(document);
  EXPECT_TRUE(has(message, "arms.left.rcm")) << message;
  EXPECT_TRUE(has(message, "the robot base")) << message;
}

}  // namespace lapsurgie::teleop
