// Trainer box (the simulator's scene): the shipped file, its compiled-in
// copy, its agreement with the default console configuration, and the
// refusals of bad files (naming the file, the key and the rule).
#include "core_test_paths.hpp"
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/sim/shipped_trainer_box.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/teleop/config_file.hpp"

namespace lapsurgie::sim {
namespace {

using nlohmann::json;
using teleop::Arm;
namespace fs = std::filesystem;

fs::path trainer_box_file() {
  return fs::path(LAPSURGIE_SHIPPED_PROFILE_FILE).parent_path().parent_path() / "trainer" /
         "trainer-box.json";
}

json reference_document() {
  std::ifstream stream(trainer_box_file());
  EXPECT_TRUE(stream) << trainer_box_file();
  return json::parse(stream);
}

// The refusal message of a document; it must start with the file name.
std::string refusal(const json& document) {
  const auto parsed = parse_trainer_box(document.dump(), "bad.json");
  EXPECT_FALSE(parsed.has_value()) << document.dump();
  if (parsed) return {};
  EXPECT_EQ(parsed.error().message.rfind("bad.json: ", 0), 0u) << parsed.error().message;
  return parsed.error().message;
}

TEST(TrainerBox, ShippedFileLoadsWithItsGeometry) {
  const auto loaded = load_trainer_box(trainer_box_file());
  ASSERT_TRUE(loaded) << loaded.error().message;
  const TrainerBox& box = loaded.value();
  EXPECT_EQ(box.source, trainer_box_file().string());
  EXPECT_EQ(box.base_p_top_center, Eigen::Vector3d(0.35, 0.0, -0.10));
  EXPECT_EQ(box.size, Eigen::Vector3d(0.30, 0.30, 0.20));
  EXPECT_NEAR(box.floor_z(), -0.30, 1e-15);
  EXPECT_EQ(box.port(Arm::left), Eigen::Vector3d(0.35, 0.06, -0.10));
  EXPECT_EQ(box.port(Arm::right), Eigen::Vector3d(0.35, -0.06, -0.10));
  EXPECT_EQ(box.base_p_camera_port, Eigen::Vector3d(0.30, 0.0, -0.10));
  ASSERT_EQ(box.pegs.size(), 4u);
  ASSERT_EQ(box.rings.size(), 2u);
  for (const Peg& peg : box.pegs) {
    EXPECT_NEAR(peg.base_p_foot.z(), box.floor_z(), 1e-15) << "pegs stand on the floor";
    EXPECT_DOUBLE_EQ(peg.height, 0.04);
    EXPECT_DOUBLE_EQ(peg.diameter, 0.006);
  }
  for (const Ring& ring : box.rings) {
    EXPECT_EQ(ring.base_axis, Eigen::Vector3d::UnitZ());
    EXPECT_DOUBLE_EQ(ring.inner_diameter, 0.012);
    EXPECT_DOUBLE_EQ(ring.outer_diameter, 0.020);
    EXPECT_DOUBLE_EQ(ring.thickness, 0.004);
  }
  // The protocol starts with both rings on the left pegs, front then back
  // (docs/study.md, "The simulated task"), each lying flat on a straw.
  EXPECT_EQ(box.rings[0].base_p_center.head<2>(), box.pegs[0].base_p_foot.head<2>());
  EXPECT_EQ(box.rings[1].base_p_center.head<2>(), box.pegs[2].base_p_foot.head<2>());
  EXPECT_GT(box.pegs[0].base_p_foot.y(), 0.0) << "peg 0 is on the left";
  EXPECT_LT(box.pegs[0].base_p_foot.x(), box.pegs[2].base_p_foot.x()) << "peg 0 is in front of peg 2";
  ASSERT_EQ(box.straws.size(), 4u);
  for (std::size_t s = 0; s < box.straws.size(); ++s) {
    const Straw& straw = box.straws[s];
    EXPECT_NEAR(straw.base_p_center.z(), box.floor_z() + 0.5 * straw.diameter, 1e-12);
    EXPECT_EQ(straw.base_axis, Eigen::Vector3d::UnitY());
    EXPECT_NEAR(straw.base_p_center.x() - box.pegs[s].base_p_foot.x(), 0.008, 1e-12) << "under peg " << s << "'s ring";
  }
  EXPECT_NEAR(box.rings[0].base_p_center.z(),
              box.floor_z() + box.straws[0].diameter + 0.5 * box.rings[0].thickness, 1e-12);
  EXPECT_FALSE(box.note.empty());
}

TEST(TrainerBox, StrawsAreOptionalAndCheckedLikeTheOtherKeys) {
  json document = reference_document();
  document.erase("straws");
  const auto without = parse_trainer_box(document.dump(), "ok.json");
  ASSERT_TRUE(without) << without.error().message;
  EXPECT_TRUE(without->straws.empty());
  document = reference_document();
  document["straws"][1].erase("length");
  EXPECT_EQ(refusal(document), "bad.json: key 'straws[1].length': missing (every key is required)");
  document = reference_document();
  document["straws"][0]["colour"] = "pink";
  EXPECT_EQ(refusal(document).rfind("bad.json: key 'straws[0].colour'", 0), 0u) << refusal(document);
  document = reference_document();
  document["straws"][2]["diameter"] = 0.0;
  EXPECT_EQ(refusal(document), "bad.json: key 'straws[2].diameter': must be a positive number in m (got 0)");
  document = reference_document();
  document["straws"][0]["axis"] = {0.0, 1.0, 0.5};
  EXPECT_EQ(refusal(document).rfind("bad.json: key 'straws[0].axis': must be horizontal", 0), 0u)
      << refusal(document);
  document = reference_document();
  document["straws"][3]["center"][2] = -0.29;
  EXPECT_EQ(refusal(document),
            "bad.json: key 'straws[3].center': must lie on the floor: z = floor + diameter / 2 = "
            "-0.2975 m (got -0.29)");
  document = reference_document();
  document["straws"] = json::array();
  for (int i = 0; i < 9; ++i) document["straws"].push_back(reference_document()["straws"][0]);
  EXPECT_EQ(refusal(document), "bad.json: key 'straws': must hold at most 8 straws (got 9)");
  document = reference_document();
  for (int i = 0; i < 7; ++i) document["rings"].push_back(reference_document()["rings"][0]);
  EXPECT_EQ(refusal(document), "bad.json: key 'rings': must hold at most 8 rings (got 9)");
}

TEST(TrainerBox, CompiledInCopyEqualsTheResourceFile) {
  std::ifstream stream(trainer_box_file());
  const std::string text((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  EXPECT_EQ(shipped_trainer_box_json(), text);
  EXPECT_EQ(shipped_trainer_box_name(), "trainer-box.json");
  const TrainerBox& shipped = shipped_trainer_box();
  const TrainerBox loaded = load_trainer_box(trainer_box_file()).value();
  EXPECT_EQ(shipped.base_p_port, loaded.base_p_port);
  EXPECT_TRUE(shipped.base_T_cam.isApprox(loaded.base_T_cam, 0.0));
}

TEST(TrainerBox, ShippedBoxMatchesTheDefaultConsoleConfiguration) {
  const TrainerBox& box = shipped_trainer_box();
  const teleop::TeleopConfig& config = teleop::default_config();
  EXPECT_TRUE(box.base_T_cam.isApprox(config.base_T_cam, 1e-15));
  for (Arm arm : teleop::kArms) {
    EXPECT_EQ(box.port(arm), config.arm(arm).base_p_rcm) << teleop::to_string(arm);
    EXPECT_TRUE(box.neutral_tip(arm).isApprox(config.arm(arm).base_T_tt_neutral, 1e-15))
        << teleop::to_string(arm);
  }
}

// The shipped endoscope (resources/config/README.md): a 30° laparoscope in
// its own port on the lid's midline 5 cm behind the instrument ports, shaft
// 15 mm in, leaning 5° from vertical towards the robot, the optic turned to
// look forward and down 65° below the horizontal; base_T_cam is its left
// eye, 2.5 mm left of the midline (the default 5 mm stereo pair centred).
TEST(TrainerBox, ShippedEndoscopeIsA30DegreeScopeInItsPortBehindTheInstrumentPorts) {
  const TrainerBox& box = shipped_trainer_box();
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const Eigen::Matrix3d& r = box.base_T_cam.linear();
  EXPECT_TRUE((r.transpose() * r).isIdentity(1e-12)) << "orthonormal";
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12) << "right-handed: x right, y down, z forward";
  // Port: on the lid, on the midline, behind (robot side of) the instrument ports.
  const Eigen::Vector3d& port = box.base_p_camera_port;
  EXPECT_DOUBLE_EQ(port.z(), box.base_p_top_center.z());
  EXPECT_DOUBLE_EQ(port.y(), 0.5 * (box.port(Arm::left).y() + box.port(Arm::right).y()));
  EXPECT_NEAR(box.port(Arm::left).x() - port.x(), 0.05, 1e-12);
  // The lens (between the eyes): 15 mm down the shaft, inside the box.
  const Eigen::Vector3d lens = box.base_T_cam * Eigen::Vector3d(0.0025, 0.0, 0.0);
  EXPECT_NEAR(lens.y(), 0.0, 1e-12) << "the stereo pair is centred on the midline";
  EXPECT_NEAR((lens - port).norm(), 0.015, 1e-4);
  EXPECT_LT(lens.z(), box.base_p_top_center.z());
  EXPECT_GT(lens.z(), box.floor_z());
  const Eigen::Vector3d shaft = (lens - port).normalized();
  EXPECT_NEAR(std::acos(-shaft.z()), 5.0 * kDeg, 0.01 * kDeg) << "5° from vertical";
  EXPECT_LT(shaft.x(), 0.0) << "leaning towards the robot";
  // The 30° optic: the optical axis 30° off the shaft, forward and down.
  const Eigen::Vector3d axis = r.col(2);
  EXPECT_NEAR(std::acos(axis.dot(shaft)), 30.0 * kDeg, 0.01 * kDeg);
  EXPECT_NEAR(axis.y(), 0.0, 1e-12);
  EXPECT_NEAR(std::asin(-axis.z()), 65.0 * kDeg, 1e-9) << "65° below the horizontal";
  EXPECT_GT(axis.x(), 0.0) << "looking forward, at the pegs";
  // Image right is the robot's right; image up points to the far side.
  EXPECT_TRUE(r.col(0).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_GT(-r.col(1).x(), 0.5);
  // At the pegs' mid-height the optical axis is over the peg square (rows at
  // x 0.33 and 0.37 m), just past its far row.
  const double reach = (box.floor_z() + 0.02 - lens.z()) / axis.z();
  const Eigen::Vector3d at_pegs = lens + reach * axis;
  EXPECT_GT(at_pegs.x(), 0.33);
  EXPECT_LT(at_pegs.x(), 0.38);
}

TEST(TrainerBox, NeutralTipsAreReachableThroughTheirPortsWithTheShippedProfile) {
  const TrainerBox& box = shipped_trainer_box();
  const kinematics::InverseMap inverse(kinematics::shipped_profile());
  for (Arm arm : teleop::kArms) {
    const auto solved = inverse.solve(box.neutral_tip(arm), box.port(arm));
    EXPECT_EQ(solved.status, kinematics::Status::ok) << solved.error;
    EXPECT_NEAR(solved.theta1, 0.0, 1e-9);
    EXPECT_NEAR(solved.theta2, 0.0, 1e-9);
    EXPECT_NEAR(solved.insertion, 0.1077, 1e-3);
  }
}

TEST(TrainerBox, RefusesAMissingKeyNamingIt) {
  for (const char* key : {"box", "ports", "pegs", "rings", "base_T_cam", "neutral_tips", "board",
                          "calibration_camera"}) {
    json document = reference_document();
    document.erase(key);
    EXPECT_EQ(refusal(document), std::string("bad.json: key '") + key +
                                     "': missing (every key is required)");
  }
  json document = reference_document();
  document["ports"].erase("camera");
  EXPECT_EQ(refusal(document), "bad.json: key 'ports.camera': missing (every key is required)");
  document = reference_document();
  document["pegs"][2].erase("diameter");
  EXPECT_EQ(refusal(document), "bad.json: key 'pegs[2].diameter': missing (every key is required)");
  document = reference_document();
  document.erase("note");
  EXPECT_TRUE(parse_trainer_box(document.dump(), "ok.json")) << "the note is optional";
}

TEST(TrainerBox, RefusesWrongTypes) {
  json document = reference_document();
  document["box"]["size"] = "large";
  EXPECT_EQ(refusal(document),
            "bad.json: key 'box.size': must be an array of 3 positive numbers in m");
  document = reference_document();
  document["pegs"] = json::object();
  EXPECT_EQ(refusal(document), "bad.json: key 'pegs': must be an array (got object)");
  document = reference_document();
  document["rings"][0]["thickness"] = "thin";
  EXPECT_EQ(refusal(document),
            "bad.json: key 'rings[0].thickness': must be a number in m (got string)");
  document = reference_document();
  document["ports"]["left"] = {0.35, "y", -0.1};
  EXPECT_EQ(refusal(document),
            "bad.json: key 'ports.left': must be an array of 3 finite numbers in m");
  document = reference_document();
  document["note"] = 3;
  EXPECT_EQ(refusal(document), "bad.json: key 'note': must be a string");
  EXPECT_EQ(refusal(json::array()), "bad.json: the document must be a JSON object");
}

TEST(TrainerBox, RefusesNegativeSizesAndBadGeometry) {
  json document = reference_document();
  document["box"]["size"][2] = -0.2;
  EXPECT_EQ(refusal(document),
            "bad.json: key 'box.size': must be an array of 3 positive numbers in m (got [0.3, "
            "0.3, -0.2])");
  document = reference_document();
  document["pegs"][1]["height"] = -0.04;
  EXPECT_EQ(refusal(document),
            "bad.json: key 'pegs[1].height': must be a positive number in m (got -0.04)");
  document = reference_document();
  document["rings"][1]["outer_diameter"] = 0.010;
  EXPECT_EQ(refusal(document),
            "bad.json: key 'rings[1].outer_diameter': must be larger than inner_diameter (0.012 "
            "m) (got 0.01)");
  document = reference_document();
  document["rings"][0]["axis"] = {0.0, 0.0, 0.0};
  EXPECT_EQ(refusal(document), "bad.json: key 'rings[0].axis': must be a direction: not all zero");
  document = reference_document();
  document["neutral_tips"]["right"]["q"] = {0.0, 0.0, 0.0, 1.01};
  EXPECT_EQ(refusal(document),
            "bad.json: key 'neutral_tips.right.q': must be a unit quaternion [x, y, z, w], |q| "
            "within 1e-06 of 1 (got |q| = 1.01)");
}

TEST(TrainerBox, RefusesUnknownKeysInvalidJsonAndMissingFiles) {
  json document = reference_document();
  document["box"]["colour"] = "green";
  EXPECT_EQ(refusal(document),
            "bad.json: key 'box.colour': unknown key (allowed: top_center, size)");
  const auto broken = parse_trainer_box("{\"box\": ", "broken.json");
  ASSERT_FALSE(broken);
  EXPECT_EQ(broken.error().message.rfind("broken.json: not valid JSON: ", 0), 0u)
      << broken.error().message;
  const fs::path missing =
      fs::temp_directory_path() / ("no-such-box-" + std::to_string(::getpid()) + ".json");
  const auto absent = load_trainer_box(missing);
  ASSERT_FALSE(absent);
  EXPECT_EQ(absent.error().message, missing.string() + ": cannot be opened for reading");
}

TEST(TrainerBox, ShippedBoardAndCalibrationCameraLookAtTheLid) {
  const TrainerBox& box = shipped_trainer_box();
  EXPECT_EQ(box.base_T_board.translation(), box.base_p_top_center) << "board origin: lid centre";
  EXPECT_TRUE(box.base_T_board.linear().isIdentity(0.0)) << "board axes: base axes";
  const CalibrationCamera& calibration = box.calibration_camera;
  EXPECT_TRUE(calibration.base_T_cam.translation().isApprox(Eigen::Vector3d(0.10, 0.0, 0.40)));
  const Eigen::Vector3d to_lid =
      (box.base_p_top_center - calibration.base_T_cam.translation()).normalized();
  EXPECT_GT(calibration.base_T_cam.linear().col(2).dot(to_lid), 1.0 - 1e-12) << "optical axis";
  EXPECT_TRUE(calibration.base_T_cam.linear().col(0).isApprox(-Eigen::Vector3d::UnitY(), 1e-12))
      << "image x towards the robot's right";
  EXPECT_EQ(calibration.camera.eye_width, 1280);
  EXPECT_EQ(calibration.camera.eye_height, 720);
  EXPECT_DOUBLE_EQ(calibration.camera.fx, 914.0);
  EXPECT_DOUBLE_EQ(calibration.camera.fps, 10.0);
  EXPECT_TRUE(find_stereo_camera_violation(calibration.camera).empty());
}

TEST(TrainerBox, RefusesBadBoardAndCalibrationCamera) {
  json document = reference_document();
  document["board"]["origin"] = {0, 0, 0};
  EXPECT_EQ(refusal(document),
            "bad.json: key 'board.origin': unknown key (allowed: base_T_board)");
  document = reference_document();
  document["board"].erase("base_T_board");
  EXPECT_EQ(refusal(document),
            "bad.json: key 'board.base_T_board': missing (every key is required)");
  document = reference_document();
  document["calibration_camera"]["base_T_cam"]["q"] = {0.0, 0.0, 0.0, 2.0};
  EXPECT_EQ(refusal(document),
            "bad.json: key 'calibration_camera.base_T_cam.q': must be a unit quaternion [x, y, z, "
            "w], |q| within 1e-06 of 1 (got |q| = 2)");
  document = reference_document();
  document["calibration_camera"]["lens"] = "wide";
  EXPECT_EQ(refusal(document),
            "bad.json: key 'calibration_camera.lens': unknown key (allowed: base_T_cam, camera)");
  document = reference_document();
  document["calibration_camera"]["camera"].erase("fps");
  EXPECT_EQ(refusal(document),
            "bad.json: key 'calibration_camera.camera.fps': missing (every key is required)");
  document = reference_document();
  document["calibration_camera"]["camera"]["zoom"] = 2;
  EXPECT_EQ(refusal(document).rfind("bad.json: key 'calibration_camera.camera.zoom': unknown key", 0),
            0u);
  document = reference_document();
  document["calibration_camera"]["camera"]["fps"] = -1;
  EXPECT_EQ(refusal(document),
            "bad.json: key 'calibration_camera.camera.fps': must be a number in (0, 240] Hz (got "
            "-1)");
  document = reference_document();
  document["calibration_camera"]["camera"]["eye_size_px"] = {1281, 720};
  EXPECT_EQ(refusal(document),
            "bad.json: key 'calibration_camera.camera.eye_size_px': must be even integers, width "
            "and height in [64, 4096] px (got 1281)");
}

TEST(TrainerBox, RingAxisIsNormalised) {
  json document = reference_document();
  document["rings"][0]["axis"] = {0.0, 0.0, 2.0};
  const auto parsed = parse_trainer_box(document.dump(), "ok.json");
  ASSERT_TRUE(parsed) << parsed.error().message;
  EXPECT_EQ(parsed->rings[0].base_axis, Eigen::Vector3d::UnitZ());
}

}  // namespace
}  // namespace lapsurgie::sim
