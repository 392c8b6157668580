#include "lapsurgie/sim/calibration_targets.hpp"

#include <cmath>
#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <optional>
#include <utility>

namespace lapsurgie::sim {
namespace {

using calibration::BoardMarker;
using calibration::CharucoBoardSpec;
using calibration::TrainerBoardSpec;

constexpr double kMountOffset = 0.030;  // m along the tip's y axis

std::optional<cv::aruco::PREDEFINED_DICTIONARY_NAME> dictionary_named(std::string_view name) {
  using D = cv::aruco::PREDEFINED_DICTIONARY_NAME;
  static constexpr std::pair<std::string_view, D> kNames[] = {
      {"DICT_4X4_50", D::DICT_4X4_50},       {"DICT_4X4_100", D::DICT_4X4_100},
      {"DICT_4X4_250", D::DICT_4X4_250},     {"DICT_4X4_1000", D::DICT_4X4_1000},
      {"DICT_5X5_50", D::DICT_5X5_50},       {"DICT_5X5_100", D::DICT_5X5_100},
      {"DICT_5X5_250", D::DICT_5X5_250},     {"DICT_5X5_1000", D::DICT_5X5_1000},
      {"DICT_6X6_50", D::DICT_6X6_50},       {"DICT_6X6_100", D::DICT_6X6_100},
      {"DICT_6X6_250", D::DICT_6X6_250},     {"DICT_6X6_1000", D::DICT_6X6_1000},
      {"DICT_7X7_50", D::DICT_7X7_50},       {"DICT_7X7_100", D::DICT_7X7_100},
      {"DICT_7X7_250", D::DICT_7X7_250},     {"DICT_7X7_1000", D::DICT_7X7_1000},
      {"DICT_ARUCO_ORIGINAL", D::DICT_ARUCO_ORIGINAL}};
  for (const auto& [text, value] : kNames) {
    if (text == name) return value;
  }
  return std::nullopt;
}

cv::Ptr<cv::aruco::CharucoBoard> opencv_board(const CharucoBoardSpec& board) {
  const auto name = dictionary_named(board.dictionary);
  if (!name) return {};
  return cv::aruco::CharucoBoard::create(board.squares_x, board.squares_y,
                                         static_cast<float>(board.square_length),
                                         static_cast<float>(board.marker_length),
                                         cv::aruco::getPredefinedDictionary(*name));
}

}  // namespace

const TrainerBoardSpec& simulated_trainer_board() {
  static const TrainerBoardSpec board = [] {
    TrainerBoardSpec spec;
    spec.source = "simulated trainer board (lapsurgie-sim)";
    spec.dictionary = "DICT_4X4_50";
    constexpr std::array<std::array<double, 2>, 8> kCentresMm{
        {{-100, -105}, {0, -105}, {100, -105}, {-100, 105}, {0, 105}, {100, 105}, {-100, 0},
         {100, 0}}};
    for (std::size_t i = 0; i < kCentresMm.size(); ++i) {
      BoardMarker marker;
      marker.id = 10 + static_cast<int>(i);
      marker.size = 0.030;
      marker.board_p_center = Eigen::Vector2d(kCentresMm[i][0], kCentresMm[i][1]) * 1e-3;
      spec.markers.push_back(marker);
    }
    spec.board_p_port[teleop::index_of(teleop::Arm::left)] = Eigen::Vector3d(0.0, 0.060, 0.0);
    spec.board_p_port[teleop::index_of(teleop::Arm::right)] = Eigen::Vector3d(0.0, -0.060, 0.0);
    return spec;
  }();
  return board;
}

const CharucoBoardSpec& simulated_tip_target() {
  static const CharucoBoardSpec board = [] {
    CharucoBoardSpec spec;
    spec.source = "simulated tip target (lapsurgie-sim)";
    spec.dictionary = "DICT_4X4_50";
    spec.squares_x = 5;
    spec.squares_y = 4;
    spec.square_length = 0.006;
    spec.marker_length = 0.0045;
    spec.first_marker_id = 0;
    return spec;
  }();
  return board;
}

std::array<Eigen::Vector3d, 4> marker_corners(const BoardMarker& marker) {
  const double h = 0.5 * marker.size;
  const Eigen::Rotation2Dd turn(marker.rotation);
  constexpr std::array<std::array<double, 2>, 4> kUnit{{{-1, 1}, {1, 1}, {1, -1}, {-1, -1}}};
  std::array<Eigen::Vector3d, 4> out;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d p = marker.board_p_center + turn * Eigen::Vector2d(kUnit[i][0] * h,
                                                                             kUnit[i][1] * h);
    out[i] = Eigen::Vector3d(p.x(), p.y(), 0.0);
  }
  return out;
}

MarkerCells marker_cells(std::string_view dictionary, int id) {
  MarkerCells cells;
  const auto name = dictionary_named(dictionary);
  if (!name) return cells;
  const cv::Ptr<cv::aruco::Dictionary> dict = cv::aruco::getPredefinedDictionary(*name);
  if (id < 0 || id >= dict->bytesList.rows) return cells;
  cells.side = dict->markerSize + 2;
  cv::Mat image;
  cv::aruco::drawMarker(dict, id, cells.side, image, 1);  // one pixel per cell
  cells.black.resize(static_cast<std::size_t>(cells.side * cells.side));
  for (int r = 0; r < cells.side; ++r) {
    for (int c = 0; c < cells.side; ++c) {
      cells.black[static_cast<std::size_t>(r * cells.side + c)] = image.at<std::uint8_t>(r, c) < 128;
    }
  }
  return cells;
}

std::vector<PrintedMarker> charuco_markers(const CharucoBoardSpec& board) {
  std::vector<PrintedMarker> out;
  const cv::Ptr<cv::aruco::CharucoBoard> cv_board = opencv_board(board);
  if (!cv_board) return out;
  for (std::size_t i = 0; i < cv_board->objPoints.size(); ++i) {
    PrintedMarker marker;
    marker.id = cv_board->ids[i] + board.first_marker_id;
    for (std::size_t k = 0; k < 4; ++k) {
      const cv::Point3f& p = cv_board->objPoints[i][k];
      marker.board_p_corners[k] = Eigen::Vector3d(p.x, p.y, p.z);
    }
    out.push_back(marker);
  }
  return out;
}

std::vector<Eigen::Vector2d> charuco_black_squares(const CharucoBoardSpec& board) {
  // Every square without a marker is black (OpenCV's layout, whichever parity it uses).
  std::vector<bool> has_marker(static_cast<std::size_t>(board.squares_x * board.squares_y), false);
  for (const PrintedMarker& m : charuco_markers(board)) {
    const Eigen::Vector3d centre = 0.25 * (m.board_p_corners[0] + m.board_p_corners[1] +
                                           m.board_p_corners[2] + m.board_p_corners[3]);
    const int x = static_cast<int>(std::floor(centre.x() / board.square_length));
    const int y = static_cast<int>(std::floor(centre.y() / board.square_length));
    if (x >= 0 && x < board.squares_x && y >= 0 && y < board.squares_y) {
      has_marker[static_cast<std::size_t>(y * board.squares_x + x)] = true;
    }
  }
  std::vector<Eigen::Vector2d> out;
  for (int y = 0; y < board.squares_y; ++y) {
    for (int x = 0; x < board.squares_x; ++x) {
      if (has_marker[static_cast<std::size_t>(y * board.squares_x + x)]) continue;
      out.emplace_back(x * board.square_length, y * board.square_length);
    }
  }
  return out;
}

Eigen::Vector3d charuco_printed_side(const CharucoBoardSpec& board) {
  const std::vector<PrintedMarker> markers = charuco_markers(board);
  if (markers.empty()) return Eigen::Vector3d::UnitZ();
  const auto& c = markers.front().board_p_corners;
  // As printed: corner 0 → 1 runs right, 0 → 3 down; a viewer's z looks into the face.
  return -(c[1] - c[0]).cross(c[3] - c[0]).normalized();
}

Eigen::Isometry3d tip_target_mount(const TrainerBox& box) {
  const Eigen::Isometry3d& tip = box.neutral_tip(teleop::Arm::right);
  const CharucoBoardSpec& board = simulated_tip_target();
  const Eigen::Vector3d centre = tip * Eigen::Vector3d(0.0, kMountOffset, 0.0);
  // Printed face towards the lens, board x along the image's x: upright in
  // the endoscope image at the neutral pose.
  const Eigen::Vector3d z =
      charuco_printed_side(board).z() * (box.base_T_cam.translation() - centre).normalized();
  const Eigen::Vector3d image_x = box.base_T_cam.linear().col(0);
  const Eigen::Vector3d x = (image_x - image_x.dot(z) * z).normalized();
  Eigen::Isometry3d base_T_target = Eigen::Isometry3d::Identity();
  base_T_target.linear().col(0) = x;
  base_T_target.linear().col(1) = z.cross(x);
  base_T_target.linear().col(2) = z;
  const Eigen::Vector3d board_centre(0.5 * board.squares_x * board.square_length,
                                     0.5 * board.squares_y * board.square_length, 0.0);
  base_T_target.translation() = centre - base_T_target.linear() * board_centre;
  return tip.inverse() * base_T_target;
}

Eigen::Isometry3d base_T_tip_target(const TrainerBox& box, const Eigen::Isometry3d& right_tip) {
  return right_tip * tip_target_mount(box);
}

}  // namespace lapsurgie::sim
