#include "commands.hpp"

#include <map>

#include "image_folder.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/calibration/input_files.hpp"
#include "report.hpp"

namespace lapsurgie::calib_cli {
namespace {

using calibration::CameraIntrinsics;
using calibration::GrayImage;
namespace fs = std::filesystem;

template <typename Board, typename Load>
Expected<Board> board_option(const Arguments& arguments, const char* option, const Board& shipped,
                             Load load) {
  const std::string value = arguments.value_or(option, "shipped");
  if (value == "shipped") return shipped;
  return load(fs::path(value));
}

// Every image the same size (and that of the intrinsics, when they are given).
std::string size_problem(const fs::path& file, const GrayImage& image, int width, int height,
                         const char* whose) {
  if (image.width == width && image.height == height) return {};
  return file.string() + ": " + std::to_string(image.width) + "x" + std::to_string(image.height) +
         " px, but " + whose + " " + std::to_string(width) + "x" + std::to_string(height) + " px";
}

// Feeds each image to `add` (image, file) → FrameCheck and prints the verdict;
// refuses unreadable images and changes of size.
template <typename Add>
std::string feed_images(const std::vector<fs::path>& files, const CameraIntrinsics* intrinsics,
                        Add add) {
  int width = intrinsics ? intrinsics->width : 0;
  int height = intrinsics ? intrinsics->height : 0;
  const char* whose = intrinsics ? "the intrinsics are for" : "the first image is";
  for (const fs::path& file : files) {
    const auto image = read_gray_image(file);
    if (!image) return image.error().message;
    if (width == 0) {
      width = image->width;
      height = image->height;
    }
    if (std::string problem = size_problem(file, *image, width, height, whose); !problem.empty()) {
      return problem;
    }
    print_frame(file.filename().string(), add(*image, file));
  }
  return {};
}

template <typename Session, typename ToJson>
int solve_and_finish(std::string_view kind, const Session& session, ToJson to_json,
                     const Arguments& arguments) {
  const auto result = session.solve(calibration::unix_millis_now());
  const Expected<std::string> document =
      result ? Expected<std::string>(to_json(*result)) : Expected<std::string>(result.error());
  return finish(kind, session.progress(), document, arguments.at("out"));
}

}  // namespace

int run_intrinsics(const Arguments& arguments) {
  const auto board = board_option(arguments, "board", calibration::shipped_charuco_board(),
                                  calibration::load_charuco_board);
  if (!board) return bad_input(board.error().message);
  const auto files = list_images(arguments.at("images"));
  if (!files) return bad_input(files.error().message);
  calibration::IntrinsicsSession session(arguments.at("camera"), *board);
  const std::string problem = feed_images(*files, nullptr, [&](const GrayImage& image, const fs::path& file) {
    return session.add_frame(image.view(), file.filename().string());
  });
  if (!problem.empty()) return bad_input(problem);
  return solve_and_finish("intrinsics", session, calibration::intrinsics_to_json, arguments);
}

int run_rcm(const Arguments& arguments) {
  const auto board = board_option(arguments, "board", calibration::shipped_trainer_board(),
                                  calibration::load_trainer_board);
  if (!board) return bad_input(board.error().message);
  const auto intrinsics = calibration::load_camera_intrinsics(arguments.at("intrinsics"));
  if (!intrinsics) return bad_input(intrinsics.error().message);
  const auto base_T_camera = calibration::load_camera_pose(arguments.at("camera-pose"));
  if (!base_T_camera) return bad_input(base_T_camera.error().message);
  const auto files = list_images(arguments.at("images"));
  if (!files) return bad_input(files.error().message);
  calibration::RcmSession session(*board, *intrinsics, *base_T_camera);
  const std::string problem =
      feed_images(*files, &*intrinsics, [&](const GrayImage& image, const fs::path& file) {
        return session.add_frame(image.view(), file.filename().string());
      });
  if (!problem.empty()) return bad_input(problem);
  return solve_and_finish("rcm", session, calibration::rcm_to_json, arguments);
}

int run_registration(const Arguments& arguments) {
  const auto target = board_option(arguments, "target", calibration::shipped_charuco_board(),
                                   calibration::load_charuco_board);
  if (!target) return bad_input(target.error().message);
  const auto intrinsics = calibration::load_camera_intrinsics(arguments.at("intrinsics"));
  if (!intrinsics) return bad_input(intrinsics.error().message);
  const auto poses = calibration::load_gripper_poses(arguments.at("poses"));
  if (!poses) return bad_input(poses.error().message);
  const auto files = list_images(arguments.at("images"));
  if (!files) return bad_input(files.error().message);
  // Every image needs its pose, and every pose its image (a typo is not a pose).
  std::map<std::string, Eigen::Isometry3d> base_T_gripper;
  for (const auto& pose : *poses) base_T_gripper.emplace(pose.image, pose.base_T_gripper);
  for (const fs::path& file : *files) {
    if (base_T_gripper.count(file.filename().string()) == 0) {
      return bad_input(arguments.at("poses") + ": has no pose for the image " + file.string());
    }
  }
  if (base_T_gripper.size() != files->size()) {
    for (const auto& pose : *poses) {
      if (!fs::exists(fs::path(arguments.at("images")) / pose.image)) {
        return bad_input(arguments.at("poses") + ": the image \"" + pose.image + "\" is not in " +
                         arguments.at("images"));
      }
    }
  }
  calibration::RegistrationSession session(*target, *intrinsics);
  const std::string problem =
      feed_images(*files, &*intrinsics, [&](const GrayImage& image, const fs::path& file) {
        const std::string name = file.filename().string();
        return session.add_frame(image.view(), base_T_gripper.at(name), name);
      });
  if (!problem.empty()) return bad_input(problem);
  return solve_and_finish("registration", session, calibration::registration_to_json, arguments);
}

}  // namespace lapsurgie::calib_cli
