// Judging a calibration directory (load_calibration_set) with an injected
// "now", the atomic writer, and the CLI's input files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "calibration_files_fixtures.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/calibration/input_files.hpp"

namespace lapsurgie::calibration {
namespace {

using nlohmann::json;
using namespace calibration_fixtures;
namespace fs = std::filesystem;

constexpr UnixMillis kHour = 3600 * 1000;
constexpr double kDay = 24 * 3600.0;

class CalibrationSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::path(::testing::TempDir()) /
                 ("calibration-set-" + std::to_string(::getpid()) + "-" +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  void write(const fs::path& file, const std::string& text) {
    const auto written = write_calibration_file(file, text);
    ASSERT_TRUE(written) << written.error().message;
  }

  fs::path directory_;
};

TEST_F(CalibrationSetTest, MissingFilesAreNotValidAndSayWhy) {
  const CalibrationSet absent = load_calibration_set(directory_, kSampleTime, kDay);
  EXPECT_FALSE(absent.rcm_status.valid);
  EXPECT_EQ(absent.rcm_status.reason, "no RCM calibration in " + directory_.string() + " (no such directory)");
  fs::create_directories(directory_);
  const CalibrationSet empty = load_calibration_set(directory_, kSampleTime, kDay);
  EXPECT_FALSE(empty.rcm);
  EXPECT_FALSE(empty.rcm_status.valid);
  EXPECT_EQ(empty.rcm_status.reason, "no RCM calibration in " + directory_.string() + " (rcm.json missing)");
  EXPECT_FALSE(empty.registration);
  EXPECT_FALSE(empty.registration_present);
  EXPECT_FALSE(empty.registration_status.valid);
  EXPECT_EQ(empty.registration_status.reason, "none");
}

TEST_F(CalibrationSetTest, FreshFilesWithinTheirRulesAreValid) {
  write(rcm_file(directory_), rcm_to_json(sample_rcm()));
  write(registration_file(directory_), registration_to_json(sample_registration()));
  EXPECT_EQ(rcm_file(directory_), directory_ / "rcm.json");
  EXPECT_EQ(intrinsics_file(directory_, "endoscope"), directory_ / "intrinsics-endoscope.json");
  const CalibrationSet set = load_calibration_set(directory_, kSampleTime + 2 * kHour, kDay);
  ASSERT_TRUE(set.rcm_status.valid) << set.rcm_status.reason;
  ASSERT_TRUE(set.rcm);
  EXPECT_EQ(set.rcm_status.source, rcm_file(directory_).string());
  EXPECT_EQ(set.rcm_status.time, kSampleTime);
  EXPECT_LT((set.rcm->base_p_rcm[1] - Eigen::Vector3d(0.35, -0.06, -0.1)).norm(), 1e-12);
  ASSERT_TRUE(set.registration_status.valid) << set.registration_status.reason;
  EXPECT_TRUE(set.registration_present);
  ASSERT_TRUE(set.registration);
  EXPECT_EQ(set.registration_status.time, kSampleTime);
  // Made exactly now, and exactly max_age ago, still count.
  EXPECT_TRUE(load_calibration_set(directory_, kSampleTime, kDay).rcm_status.valid);
  EXPECT_TRUE(load_calibration_set(directory_, kSampleTime + 24 * kHour, kDay).rcm_status.valid);
}

TEST_F(CalibrationSetTest, OldOrFutureFilesAreNotValid) {
  write(rcm_file(directory_), rcm_to_json(sample_rcm()));
  const std::string file = rcm_file(directory_).string();
  const CalibrationSet old = load_calibration_set(directory_, kSampleTime + 25 * kHour, kDay);
  EXPECT_FALSE(old.rcm_status.valid);
  EXPECT_FALSE(old.rcm);
  EXPECT_EQ(old.rcm_status.time, kSampleTime);
  EXPECT_EQ(old.rcm_status.reason, file + ": made at 2026-03-01T10:00:00.250Z, 25.0 h ago: older "
                                          "than the 24.0 h allowed; calibrate again");
  const CalibrationSet future = load_calibration_set(directory_, kSampleTime - 1, kDay);
  EXPECT_FALSE(future.rcm_status.valid);
  EXPECT_EQ(future.rcm_status.reason, file + ": made at 2026-03-01T10:00:00.250Z, after now "
                                             "(2026-03-01T10:00:00.249Z): check the clock, then "
                                             "calibrate again");
  EXPECT_FALSE(load_calibration_set(directory_, kSampleTime, 0.0).rcm_status.valid);
}

// Age alone must not take the port from a procedure under way: the file's
// port comes with expired=true (the supervisor keeps an engaged arm and
// refuses the next engage); any other problem is not an expiry.
TEST_F(CalibrationSetTest, AFileTooOldButOtherwiseGoodIsExpiredWithItsPort) {
  write(rcm_file(directory_), rcm_to_json(sample_rcm()));
  write(registration_file(directory_), registration_to_json(sample_registration()));
  const CalibrationSet old = load_calibration_set(directory_, kSampleTime + 25 * kHour, kDay);
  EXPECT_FALSE(old.rcm_status.valid);
  EXPECT_TRUE(old.rcm_status.expired);
  EXPECT_FALSE(old.rcm);  // not valid: never used as such
  ASSERT_TRUE(old.expired_rcm);
  EXPECT_TRUE(old.registration_status.expired);
  EXPECT_TRUE(old.expired_registration);
  for (teleop::Arm arm : teleop::kArms) {
    const auto expired = expired_rcm_calibration(old, arm);
    ASSERT_TRUE(expired) << teleop::to_string(arm);
    EXPECT_FALSE(expired->valid);
    EXPECT_TRUE(expired->expired);
    // The port the file holds (as a fresh load of it reads it).
    const CalibrationSet same_file = load_calibration_set(directory_, kSampleTime, kDay);
    ASSERT_TRUE(same_file.rcm);
    EXPECT_EQ(expired->base_p_rcm, same_file.rcm->base_p_rcm[teleop::index_of(arm)]);
    EXPECT_LT((expired->base_p_rcm - sample_rcm().base_p_rcm[teleop::index_of(arm)]).norm(), 1e-6);
    EXPECT_NE(expired->reason.find("older than the 24.0 h allowed"), std::string::npos) << expired->reason;
  }

  const CalibrationSet fresh = load_calibration_set(directory_, kSampleTime + kHour, kDay);
  EXPECT_TRUE(fresh.rcm_status.valid);
  EXPECT_FALSE(fresh.rcm_status.expired);
  EXPECT_FALSE(expired_rcm_calibration(fresh, teleop::Arm::left));

  // From the future (a clock that disagrees) is not an expiry.
  const CalibrationSet future = load_calibration_set(directory_, kSampleTime - 1, kDay);
  EXPECT_FALSE(future.rcm_status.expired);
  EXPECT_FALSE(expired_rcm_calibration(future, teleop::Arm::left));

  // Old and over its rules: refused for its rules too, not merely expired.
  RcmResult spread = sample_rcm();
  spread.port_spread[0] = 0.0012;
  write(rcm_file(directory_), rcm_to_json(spread));
  const CalibrationSet bad = load_calibration_set(directory_, kSampleTime + 25 * kHour, kDay);
  EXPECT_FALSE(bad.rcm_status.valid);
  EXPECT_FALSE(bad.rcm_status.expired);
  EXPECT_FALSE(expired_rcm_calibration(bad, teleop::Arm::right));
}

TEST_F(CalibrationSetTest, ResidualsOverTheRulesAreNotValid) {
  RcmResult rcm = sample_rcm();
  rcm.port_spread[1] = 0.0012;
  write(rcm_file(directory_), rcm_to_json(rcm));
  RegistrationResult registration = sample_registration();
  registration.rotation_spread = 0.6 * M_PI / 180.0;
  write(registration_file(directory_), registration_to_json(registration));
  const CalibrationSet set = load_calibration_set(directory_, kSampleTime, kDay);
  EXPECT_FALSE(set.rcm_status.valid);
  EXPECT_EQ(set.rcm_status.reason, rcm_file(directory_).string() +
                                       ": the right port's spread across frames is 1.20 mm, over "
                                       "the 1.0 mm rule; calibrate again");
  EXPECT_FALSE(set.registration_status.valid);
  EXPECT_TRUE(set.registration_present);
  EXPECT_EQ(set.registration_status.reason,
            registration_file(directory_).string() +
                ": the rotation spread across poses is 0.60 deg, over the 0.5 deg rule; calibrate again");
  registration.rotation_spread = 0.001;
  registration.translation_spread = 0.0025;
  write(registration_file(directory_), registration_to_json(registration));
  EXPECT_EQ(load_calibration_set(directory_, kSampleTime, kDay).registration_status.reason,
            registration_file(directory_).string() +
                ": the translation spread across poses is 2.50 mm, over the 2.0 mm rule; calibrate again");
}

TEST_F(CalibrationSetTest, RefusedFilesGiveTheReadersMessage) {
  json document = json::parse(rcm_to_json(sample_rcm()));
  document["version"] = 2;
  write(rcm_file(directory_), document.dump());
  const CalibrationSet set = load_calibration_set(directory_, kSampleTime, kDay);
  EXPECT_FALSE(set.rcm_status.valid);
  EXPECT_EQ(set.rcm_status.reason, rcm_file(directory_).string() + ": key 'version': must be 1 (got 2)");
  EXPECT_EQ(set.rcm_status.source, rcm_file(directory_).string());
}

TEST_F(CalibrationSetTest, WritingReplacesTheFileAndLeavesNoTemporary) {
  const fs::path file = directory_ / "nested" / "rcm.json";
  write(file, "first\n");
  write(file, "second\n");
  std::ifstream stream(file);
  std::string text((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "second\n");
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(file.parent_path())) ++entries;
  EXPECT_EQ(entries, 1);
  const auto refused = write_calibration_file("/proc/no-such/rcm.json", "x");
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message.rfind("/proc/no-such/rcm.json: cannot be written: ", 0), 0u)
      << refused.error().message;
}

TEST(CalibrationInputFiles, IntrinsicsFromACalibrationOrAStereoCameraFile) {
  const auto calibrated = parse_camera_intrinsics(intrinsics_to_json(sample_intrinsics()), "i.json");
  ASSERT_TRUE(calibrated) << calibrated.error().message;
  EXPECT_NEAR(calibrated->fx, 914.123457, 1e-9);
  EXPECT_NEAR(calibrated->distortion[0], -0.123456789012, 1e-15);
  const auto stereo = parse_camera_intrinsics(
      R"({"eye_size_px": [640, 480], "fps": 30, "focal_length_px": [500, 501],
          "principal_point_px": [319.5, 239.5], "baseline_mm": 5})",
      "eye.json");
  ASSERT_TRUE(stereo) << stereo.error().message;
  EXPECT_EQ(stereo->width, 640);
  EXPECT_EQ(stereo->fy, 501.0);
  EXPECT_EQ(stereo->cx, 319.5);
  EXPECT_EQ(stereo->distortion[0], 0.0);
  const auto wrong_kind = parse_camera_intrinsics(rcm_to_json(sample_rcm()), "rcm.json");
  ASSERT_FALSE(wrong_kind);
  EXPECT_EQ(wrong_kind.error().message, "rcm.json: key 'kind': must be "
                                        "\"lapsurgie.calibration.intrinsics\" (got "
                                        "\"lapsurgie.calibration.rcm\")");
}

TEST(CalibrationInputFiles, CameraPoseAndGripperPoses) {
  const Eigen::Isometry3d pose = sample_pose(0.4, Eigen::Vector3d(0.1, 0.2, 0.3));
  const auto read = parse_camera_pose(camera_pose_json(pose), "camera-pose.json");
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_LT((read->matrix() - pose.matrix()).norm(), 1e-12);
  const auto bad = parse_camera_pose(R"({"base_T_cam": {"p": [0, 0], "q": [0, 0, 0, 1]}})", "c.json");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message,
            "c.json: key 'base_T_cam.p': must be an array of 3 finite numbers in m");

  const std::string lines = gripper_pose_line({"a.png", pose}) + "\n\n" +
                            gripper_pose_line({"b.png", Eigen::Isometry3d::Identity()}) + "\n";
  const auto poses = parse_gripper_poses(lines, "poses.jsonl");
  ASSERT_TRUE(poses) << poses.error().message;
  ASSERT_EQ(poses->size(), 2u);
  EXPECT_EQ((*poses)[1].image, "b.png");
  EXPECT_LT(((*poses)[0].base_T_gripper.matrix() - pose.matrix()).norm(), 1e-12);
  const auto duplicate = parse_gripper_poses(lines + gripper_pose_line({"a.png", pose}), "poses.jsonl");
  ASSERT_FALSE(duplicate);
  EXPECT_EQ(duplicate.error().message,
            "poses.jsonl: line 4: key 'image': must be unique (got \"a.png\" again)");
  const auto broken = parse_gripper_poses(
      lines + R"({"image": "c.png", "base_T_gripper": {"p": [0, 0, 0], "q": [0, 0, 0, 3]}})",
      "poses.jsonl");
  ASSERT_FALSE(broken);
  EXPECT_EQ(broken.error().message,
            "poses.jsonl: line 4: key 'base_T_gripper.q': must be a unit quaternion [x, y, z, w], "
            "|q| within 1e-06 of 1 (got |q| = 3)");
  EXPECT_FALSE(parse_gripper_poses("\n", "poses.jsonl"));
}

}  // namespace
}  // namespace lapsurgie::calibration
