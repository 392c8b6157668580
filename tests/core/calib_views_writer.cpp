// calib_views_writer OUT_DIR: synthetic calibration datasets with known truth
// for the lapsurgie-calib integration check (tests/integration/calib_cli_check.py).
// Writes, under OUT_DIR:
//   intrinsics/{images/*.png, board.json, truth.json}        a distorted camera, a large ChArUco board
//   rcm/{images/*.png, camera-pose.json, intrinsics.json, truth.json}   the shipped lid, static
//   registration/{images/*.png, poses.jsonl, camera.json, truth.json}   the shipped target on the tip
// Views get noise, blur and occluders; the randomness is seeded (printed).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/calibration/input_files.hpp"
#include "lapsurgie/calibration/synthetic.hpp"
#include "lapsurgie/io/pose_json.hpp"
#include "lapsurgie/sim/trainer_box.hpp"

namespace {

using namespace lapsurgie;
using calibration::CameraIntrinsics;
using calibration::ImageEffects;
namespace fs = std::filesystem;

constexpr std::uint32_t kSeed = 20260301;
constexpr double kDeg = M_PI / 180.0;

void write_text(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream stream(file);
  stream << text;
  if (!stream) throw std::runtime_error(file.string() + ": cannot be written");
}

void write_png(const fs::path& file, const calibration::GrayImage& image) {
  fs::create_directories(file.parent_path());
  const cv::Mat pixels(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  if (!cv::imwrite(file.string(), pixels)) throw std::runtime_error(file.string() + ": cannot be written");
}

std::string numbered(const char* stem, int index) {
  char name[64];
  std::snprintf(name, sizeof name, "%s-%02d.png", stem, index);
  return name;
}

// The optical frame (x right, y down, z forward) at `eye` looking at `target`.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                          const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << x, z.cross(x), z;
  pose.translation() = eye;
  return pose;
}

Eigen::Matrix3d random_tilt(std::mt19937& random, double max_angle) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
  return Eigen::AngleAxisd(max_angle * unit(random), axis).toRotationMatrix();
}

ImageEffects effects(std::mt19937& random, int index, const CameraIntrinsics& camera) {
  ImageEffects out;
  out.noise_sigma = 2.0;
  out.blur_sigma_px = index % 3 == 0 ? 0.8 : 0.4;
  out.seed = static_cast<std::uint32_t>(random());
  if (index % 4 == 1) {  // a hand over part of the image
    std::uniform_int_distribution<int> x(0, camera.width * 3 / 4);
    std::uniform_int_distribution<int> y(0, camera.height * 3 / 4);
    out.occluder = calibration::PixelRect{x(random), y(random), camera.width / 8, camera.height / 6};
  }
  return out;
}

nlohmann::ordered_json pose_json(const Eigen::Isometry3d& pose) { return io::pose_to_json(pose); }

void write_intrinsics_dataset(const fs::path& root, std::mt19937& random) {
  CameraIntrinsics camera;
  // The endoscope's size; squares of about 70 px (corners of squares under
  // ~50 px came out biased by the detection, in a first trial).
  camera.width = 1280;
  camera.height = 720;
  camera.fx = 914.0;
  camera.fy = 916.0;
  camera.cx = 641.5;
  camera.cy = 357.0;
  camera.distortion = {-0.08, 0.05, 0.0, 0.0, 0.0};
  calibration::CharucoBoardSpec board;
  board.source = "intrinsics board";
  board.squares_x = 9;
  board.squares_y = 6;
  board.square_length = 0.020;
  board.marker_length = 0.015;
  write_text(root / "board.json",
             R"({"kind": "charuco_board", "dictionary": "DICT_4X4_50", "squares": [9, 6],
  "square_mm": 20, "marker_mm": 15, "first_marker_id": 0})"
             "\n");
  const Eigen::Vector3d board_centre(0.09, 0.06, 0.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 24; ++i) {
    // The board's centre swept over a grid of image positions, tilted up to 35°.
    const double u = -0.6 + 1.2 * (i % 6) / 5.0;
    const double v = -0.5 + 1.0 * ((i / 6) % 4) / 3.0;
    const double depth = 0.26 + 0.03 * unit(random);
    Eigen::Isometry3d cam_T_board = Eigen::Isometry3d::Identity();
    cam_T_board.linear() = random_tilt(random, 35.0 * kDeg);
    const Eigen::Vector3d centre(u * depth * camera.width / (2.0 * camera.fx),
                                 v * depth * camera.height / (2.0 * camera.fy), depth);
    cam_T_board.translation() = centre - cam_T_board.linear() * board_centre;
    write_png(root / "images" / numbered("view", i),
              calibration::render_charuco_view(board, camera, cam_T_board, effects(random, i, camera)));
  }
  nlohmann::ordered_json truth;
  truth["fx"] = camera.fx;
  truth["fy"] = camera.fy;
  truth["cx"] = camera.cx;
  truth["cy"] = camera.cy;
  truth["distortion"] = camera.distortion;
  write_text(root / "truth.json", truth.dump(2) + "\n");
}

void write_rcm_dataset(const fs::path& root, std::mt19937& random) {
  const sim::TrainerBox& box = sim::shipped_trainer_box();
  const calibration::TrainerBoardSpec& board = calibration::shipped_trainer_board();
  CameraIntrinsics camera;
  camera.width = 1280;
  camera.height = 720;
  camera.fx = camera.fy = 914.0;
  camera.cx = 639.5;
  camera.cy = 359.5;
  Eigen::Isometry3d base_T_board = Eigen::Isometry3d::Identity();
  base_T_board.translation() = box.base_p_top_center;
  // The humanoid's head camera, above and behind the lid, looking at its centre.
  const Eigen::Isometry3d base_T_camera =
      look_at(box.base_p_top_center + Eigen::Vector3d(-0.22, 0.01, 0.36), box.base_p_top_center,
              Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d cam_T_board = base_T_camera.inverse() * base_T_board;
  for (int i = 0; i < 12; ++i) {
    write_png(root / "images" / numbered("lid", i),
              calibration::render_trainer_board_view(board, camera, cam_T_board,
                                                     effects(random, i, camera)));
  }
  write_text(root / "camera-pose.json", calibration::camera_pose_json(base_T_camera));
  calibration::IntrinsicsResult intrinsics;
  intrinsics.camera = "calibration_camera";
  intrinsics.intrinsics = camera;
  intrinsics.rms_reprojection_px = 0.1;
  intrinsics.max_frame_rms_px = 0.1;
  intrinsics.frames_used = 20;
  intrinsics.corners_used = 600;
  intrinsics.coverage = 0.8;
  intrinsics.board = "truth";
  intrinsics.time = calibration::unix_millis_now();
  write_text(root / "intrinsics.json", calibration::intrinsics_to_json(intrinsics));
  nlohmann::ordered_json truth;
  for (teleop::Arm arm : teleop::kArms) {
    const Eigen::Vector3d rcm = base_T_board * board.port(arm);
    truth["rcm_m"][std::string(teleop::to_string(arm))] = {rcm.x(), rcm.y(), rcm.z()};
  }
  write_text(root / "truth.json", truth.dump(2) + "\n");
}

void write_registration_dataset(const fs::path& root, std::mt19937& random) {
  const sim::TrainerBox& box = sim::shipped_trainer_box();
  const calibration::CharucoBoardSpec& target = calibration::shipped_charuco_board();
  CameraIntrinsics camera;
  camera.width = 1280;
  camera.height = 720;
  camera.fx = camera.fy = 914.0;
  camera.cx = 639.5;
  camera.cy = 359.5;
  write_text(root / "camera.json",
             R"({"note": "the endoscope, as lapsurgie-sim's default", "eye_size_px": [1280, 720],
  "fps": 60, "focal_length_px": [914.0, 914.0], "principal_point_px": [639.5, 359.5],
  "baseline_mm": 5.0})"
             "\n");
  const Eigen::Isometry3d& base_T_cam = box.base_T_cam;
  Eigen::Isometry3d gripper_T_target = Eigen::Isometry3d::Identity();
  gripper_T_target.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.4, 1.0).normalized()).toRotationMatrix();
  gripper_T_target.translation() = Eigen::Vector3d(0.004, -0.002, 0.006);
  const Eigen::Vector3d target_centre(0.015, 0.012, 0.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::string poses;
  for (int i = 0; i < 12; ++i) {
    // Printed face towards the endoscope (a ChArUco board's z points into
    // its face, so along the view), board x along image −y (a quarter turn),
    // then turned about the view axis by up to 60° and tilted up to 25°.
    Eigen::Isometry3d base_T_target = Eigen::Isometry3d::Identity();
    const double turn = unit(random) * 60.0 * kDeg;
    base_T_target.linear() =
        random_tilt(random, 25.0 * kDeg) * base_T_cam.linear() *
        Eigen::AngleAxisd(turn - 0.5 * M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    // About 8.5 cm in front of the lens, within ±12 mm of its axis.
    const double across = 0.012 * unit(random);
    const double down = 0.012 * unit(random);
    const double depth = 0.085 + 0.01 * unit(random);
    const Eigen::Vector3d centre = base_T_cam * Eigen::Vector3d(across, down, depth);
    base_T_target.translation() = centre - base_T_target.linear() * target_centre;
    const std::string name = numbered("pose", i);
    ImageEffects view_effects = effects(random, i, camera);
    view_effects.occluder.reset();  // the small target would vanish behind a hand
    write_png(root / "images" / name,
              calibration::render_charuco_view(target, camera, base_T_cam.inverse() * base_T_target,
                                               view_effects));
    poses += calibration::gripper_pose_line({name, base_T_target * gripper_T_target.inverse()}) + "\n";
  }
  write_text(root / "poses.jsonl", poses);
  nlohmann::ordered_json truth;
  truth["base_T_cam"] = pose_json(base_T_cam);
  truth["gripper_T_target"] = pose_json(gripper_T_target);
  write_text(root / "truth.json", truth.dump(2) + "\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: calib_views_writer OUT_DIR\n";
    return 1;
  }
  try {
    const fs::path root = argv[1];
    std::mt19937 random(kSeed);
    std::cout << "calib_views_writer: seed " << kSeed << "\n";
    write_intrinsics_dataset(root / "intrinsics", random);
    write_rcm_dataset(root / "rcm", random);
    write_registration_dataset(root / "registration", random);
  } catch (const std::exception& error) {
    std::cerr << "calib_views_writer: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
