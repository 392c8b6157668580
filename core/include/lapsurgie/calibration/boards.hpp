#pragma once
// The calibration targets, as human-edited JSON files (resources/calibration/,
// schema in resources/calibration/README.md; sizes in mm in the file, m here):
//
// * a ChArUco board (intrinsics; the registration target on the instrument):
//   {"note"?, "kind": "charuco_board", "dictionary": "DICT_4X4_50",
//    "squares": [5, 4], "square_mm": 5.0, "marker_mm": 3.5, "first_marker_id": 0}
//   Marker ids first_marker_id, first_marker_id + 1, … in OpenCV's order.
//   Board frame: OpenCV's (origin at the first chessboard corner's outer
//   square corner, x along the squares' first row, y down the columns as
//   printed, so z points INTO the printed face: a camera facing the target
//   sees it with cam_R_board ≈ identity).
//
// * the trainer board (RCM): ArUco markers and the ports on the trainer
//   box's lid, in the board frame (z out of the lid, metres):
//   {"note"?, "kind": "trainer_board", "dictionary": "DICT_4X4_50",
//    "markers": [{"id": 10, "size_mm": 30, "center_mm": [x, y], "rotation_deg": 0}, …],
//    "ports_mm": {"left": [x, y, z], "right": [x, y, z]}}
//   Every marker lies in the board plane z = 0, its edges along the board's
//   x/y axes turned by rotation_deg about z; its first corner (OpenCV's
//   top-left) is at (−s/2, +s/2) in the marker's own axes.
// Every key is required except "note"; unknown keys are refused; a refusal
// names the file, the dotted key and the rule, like the console configuration.

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::calibration {

struct CharucoBoardSpec {
  std::string source;                  ///< file it came from, or "shipped …"
  std::string dictionary = "DICT_4X4_50";  ///< an OpenCV predefined dictionary name
  int squares_x = 5;                   ///< ≥ 3
  int squares_y = 4;                   ///< ≥ 3
  double square_length = 0.005;        ///< m
  double marker_length = 0.0035;       ///< m, < square_length
  int first_marker_id = 0;             ///< ids first … first + markers − 1 within the dictionary

  [[nodiscard]] int marker_count() const { return (squares_x * squares_y) / 2; }
  [[nodiscard]] int corner_count() const { return (squares_x - 1) * (squares_y - 1); }
  /// The inner chessboard corner `id` in the board frame (z = 0), OpenCV's numbering.
  [[nodiscard]] Eigen::Vector3d corner(int id) const;
};

struct BoardMarker {
  int id = 0;
  double size = 0.0;                               ///< m, edge of the black square
  Eigen::Vector2d board_p_center = Eigen::Vector2d::Zero();  ///< m
  double rotation = 0.0;                           ///< rad about the board z axis
  /// The four corners in the board frame (z = 0), OpenCV's order
  /// (top-left, top-right, bottom-right, bottom-left as printed).
  [[nodiscard]] std::array<Eigen::Vector3d, 4> corners() const;
};

struct TrainerBoardSpec {
  std::string source;
  std::string dictionary = "DICT_4X4_50";
  std::vector<BoardMarker> markers;                ///< ≥ 1, ids unique
  std::array<Eigen::Vector3d, 2> board_p_port{};   ///< by teleop::index_of(arm), m

  [[nodiscard]] const Eigen::Vector3d& port(teleop::Arm arm) const {
    return board_p_port[teleop::index_of(arm)];
  }
  [[nodiscard]] const BoardMarker* marker(int id) const;
};

Expected<CharucoBoardSpec> parse_charuco_board(std::string_view json_text, std::string_view source);
Expected<CharucoBoardSpec> load_charuco_board(const std::filesystem::path& file);
Expected<TrainerBoardSpec> parse_trainer_board(std::string_view json_text, std::string_view source);
Expected<TrainerBoardSpec> load_trainer_board(const std::filesystem::path& file);

/// The shipped definitions (compiled in from resources/calibration/): the
/// simulator's trainer-box lid and the ChArUco target the simulator mounts
/// on the right instrument's wrist (also the intrinsics board).
const TrainerBoardSpec& shipped_trainer_board();
const CharucoBoardSpec& shipped_charuco_board();

/// True when `name` is an OpenCV predefined dictionary ("DICT_4X4_50" …).
bool is_known_dictionary(std::string_view name);
/// The dictionary's number of ids (0 … count − 1); 0 when `name` is unknown.
int dictionary_marker_count(std::string_view name);
/// OpenCV's cv::aruco::PREDEFINED_DICTIONARY_NAME value for `name`; −1 when unknown.
int opencv_dictionary_id(std::string_view name);

}  // namespace lapsurgie::calibration
