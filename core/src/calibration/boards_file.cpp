// The board definition files (boards.hpp; schema in resources/calibration/README.md).
#include <cmath>
#include <opencv2/aruco/dictionary.hpp>
#include <stdexcept>

#include "calibration/file_rules.hpp"
#include "calibration/shipped_boards.hpp"
#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::calibration {
namespace {

using file_rules::Json;
using io::rules::check_object;
using io::rules::describe;
using io::rules::element;
using io::rules::join;
using io::rules::refuse;

struct DictionaryName {
  const char* name;
  cv::aruco::PREDEFINED_DICTIONARY_NAME id;
};

constexpr DictionaryName kDictionaries[] = {
    {"DICT_4X4_50", cv::aruco::DICT_4X4_50},       {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
    {"DICT_4X4_250", cv::aruco::DICT_4X4_250},     {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
    {"DICT_5X5_50", cv::aruco::DICT_5X5_50},       {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
    {"DICT_5X5_250", cv::aruco::DICT_5X5_250},     {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
    {"DICT_6X6_50", cv::aruco::DICT_6X6_50},       {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
    {"DICT_6X6_250", cv::aruco::DICT_6X6_250},     {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
    {"DICT_7X7_50", cv::aruco::DICT_7X7_50},       {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
    {"DICT_7X7_250", cv::aruco::DICT_7X7_250},     {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
    {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
    {"DICT_APRILTAG_16h5", cv::aruco::DICT_APRILTAG_16h5},
    {"DICT_APRILTAG_25h9", cv::aruco::DICT_APRILTAG_25h9},
    {"DICT_APRILTAG_36h10", cv::aruco::DICT_APRILTAG_36h10},
    {"DICT_APRILTAG_36h11", cv::aruco::DICT_APRILTAG_36h11},
};

std::string in_quotes(std::string_view text) {
  std::string out(1, '"');
  out.append(text);
  out.push_back('"');
  return out;
}

void check_kind(const Json& document, const char* kind) {
  const Json& value = document.at("kind");
  if (!value.is_string() || value.get<std::string>() != kind) {
    refuse("kind", "must be " + in_quotes(kind) + " (got " + value.dump() + ")");
  }
}

// The dictionary name, checked; returns its number of ids.
int dictionary(const Json& document, std::string* name) {
  const std::string value = file_rules::text(document, "", "dictionary");
  if (!is_known_dictionary(value)) {
    refuse("dictionary",
           "must be an OpenCV predefined dictionary name like \"DICT_4X4_50\" (got " +
               in_quotes(value) + ")");
  }
  *name = value;
  return dictionary_marker_count(value);
}

CharucoBoardSpec charuco_from_json(const Json& document) {
  check_object(document, "",
               {"kind", "dictionary", "squares", "square_mm", "marker_mm", "first_marker_id"},
               {"note"});
  io::rules::optional_string(document, "", "note");
  check_kind(document, "charuco_board");
  CharucoBoardSpec out;
  const int ids = dictionary(document, &out.dictionary);
  const Json& squares = document.at("squares");
  const std::string squares_rule = "must be [x, y], two integers in [3, 100]";
  if (!squares.is_array() || squares.size() != 2) {
    refuse("squares", squares_rule + " (got " + squares.dump() + ")");
  }
  const Json pair = {{"x", squares[0]}, {"y", squares[1]}};
  try {
    out.squares_x = file_rules::integer(pair, "", "x", 3, 100);
    out.squares_y = file_rules::integer(pair, "", "y", 3, 100);
  } catch (const io::rules::Refusal&) {
    refuse("squares", squares_rule + " (got " + squares.dump() + ")");
  }
  const double square_mm = io::rules::positive_number(document, "", "square_mm", "mm");
  const double marker_mm = io::rules::positive_number(document, "", "marker_mm", "mm");
  if (!(marker_mm < square_mm)) {
    refuse("marker_mm", "must be smaller than square_mm (" + describe(square_mm) + " mm) (got " +
                            describe(marker_mm) + ")");
  }
  out.square_length = square_mm / 1000.0;
  out.marker_length = marker_mm / 1000.0;
  const int last_first = ids - out.marker_count();
  if (last_first < 0) {
    refuse("squares", "the board's " + std::to_string(out.marker_count()) + " markers need more ids than " +
                          out.dictionary + " has (" + std::to_string(ids) + ")");
  }
  const Json& first = document.at("first_marker_id");
  try {
    out.first_marker_id = file_rules::integer(document, "", "first_marker_id", 0, last_first);
  } catch (const io::rules::Refusal&) {
    refuse("first_marker_id", "must be an integer in [0, " + std::to_string(last_first) + "]: the " +
                                  std::to_string(out.marker_count()) + " markers' ids must exist in " +
                                  out.dictionary + " (" + std::to_string(ids) + " ids) (got " +
                                  first.dump() + ")");
  }
  return out;
}

BoardMarker marker_from_json(const Json& item, const std::string& path, int ids,
                             const std::string& dictionary_name) {
  check_object(item, path, {"id", "size_mm", "center_mm", "rotation_deg"});
  BoardMarker marker;
  try {
    marker.id = file_rules::integer(item, path, "id", 0, ids - 1);
  } catch (const io::rules::Refusal&) {
    refuse(join(path, "id"), "must be an id of " + dictionary_name + ", an integer in [0, " +
                                 std::to_string(ids - 1) + "] (got " + item.at("id").dump() + ")");
  }
  marker.size = io::rules::positive_number(item, path, "size_mm", "mm") / 1000.0;
  const std::vector<double> centre = file_rules::numbers(item, path, "center_mm", 2, "mm");
  marker.board_p_center = Eigen::Vector2d(centre[0], centre[1]) / 1000.0;
  const double rotation_deg = file_rules::finite_number(item, path, "rotation_deg", "deg");
  if (!(std::abs(rotation_deg) <= 360.0)) {
    refuse(join(path, "rotation_deg"),
           "must be in [-360, 360] deg (got " + describe(rotation_deg) + ")");
  }
  marker.rotation = math::deg_to_rad(rotation_deg);
  return marker;
}

// Markers may not share an id or overlap: their inscribed circles must not
// meet (a sufficient test for squares at any rotation).
void check_marker_against_earlier(const std::vector<BoardMarker>& markers, std::size_t index) {
  const BoardMarker& marker = markers[index];
  for (std::size_t k = 0; k < index; ++k) {
    const BoardMarker& other = markers[k];
    if (other.id == marker.id) {
      refuse(join(element("markers", index), "id"),
             "must be unique (got " + std::to_string(marker.id) + ", the id of " +
                 element("markers", k) + ")");
    }
    const double distance = (marker.board_p_center - other.board_p_center).norm();
    const double needed = 0.5 * (marker.size + other.size);
    if (distance < needed) {
      refuse(join(element("markers", index), "center_mm"),
             "must not overlap " + element("markers", k) + ": centres at least " +
                 describe(needed * 1000.0) + " mm apart (got " + describe(distance * 1000.0) +
                 " mm)");
    }
  }
}

TrainerBoardSpec trainer_from_json(const Json& document) {
  check_object(document, "", {"kind", "dictionary", "markers", "ports_mm"}, {"note"});
  io::rules::optional_string(document, "", "note");
  check_kind(document, "trainer_board");
  TrainerBoardSpec out;
  const int ids = dictionary(document, &out.dictionary);
  const Json& items = io::rules::array(document, "", "markers");
  if (items.empty()) refuse("markers", "must hold at least one marker (got [])");
  for (std::size_t i = 0; i < items.size(); ++i) {
    out.markers.push_back(marker_from_json(items[i], element("markers", i), ids, out.dictionary));
    check_marker_against_earlier(out.markers, i);
  }
  const Json& ports = document.at("ports_mm");
  check_object(ports, "ports_mm", {"left", "right"});
  for (teleop::Arm arm : teleop::kArms) {
    const std::string name(teleop::to_string(arm));
    out.board_p_port[teleop::index_of(arm)] = file_rules::point_mm(ports, "ports_mm", name.c_str(),
                                                                   file_rules::kBoardFrameBound, "the board");
  }
  return out;
}

}  // namespace

bool is_known_dictionary(std::string_view name) { return dictionary_marker_count(name) > 0; }

int opencv_dictionary_id(std::string_view name) {
  for (const DictionaryName& known : kDictionaries) {
    if (name == known.name) return static_cast<int>(known.id);
  }
  return -1;
}

int dictionary_marker_count(std::string_view name) {
  const int id = opencv_dictionary_id(name);
  if (id < 0) return 0;
  const auto dictionary =
      cv::aruco::getPredefinedDictionary(static_cast<cv::aruco::PREDEFINED_DICTIONARY_NAME>(id));
  return dictionary->bytesList.rows;
}

Expected<CharucoBoardSpec> parse_charuco_board(std::string_view json_text, std::string_view source) {
  auto parsed = file_rules::parse_document<CharucoBoardSpec>(json_text, source, charuco_from_json);
  if (!parsed) return parsed;
  CharucoBoardSpec board = parsed.value();
  board.source = std::string(source);
  return board;
}

Expected<CharucoBoardSpec> load_charuco_board(const std::filesystem::path& file) {
  const auto text = io::read_text_file(file);
  if (!text) return text.error();
  return parse_charuco_board(*text, file.string());
}

Expected<TrainerBoardSpec> parse_trainer_board(std::string_view json_text, std::string_view source) {
  auto parsed = file_rules::parse_document<TrainerBoardSpec>(json_text, source, trainer_from_json);
  if (!parsed) return parsed;
  TrainerBoardSpec board = parsed.value();
  board.source = std::string(source);
  return board;
}

Expected<TrainerBoardSpec> load_trainer_board(const std::filesystem::path& file) {
  const auto text = io::read_text_file(file);
  if (!text) return text.error();
  return parse_trainer_board(*text, file.string());
}

// The shipped files are checked by the tests; failing here is a build defect.
const TrainerBoardSpec& shipped_trainer_board() {
  static const TrainerBoardSpec board = [] {
    auto parsed = parse_trainer_board(shipped_trainer_board_json(), shipped_trainer_board_name());
    if (!parsed) throw std::logic_error(parsed.error().message);
    return parsed.value();
  }();
  return board;
}

const CharucoBoardSpec& shipped_charuco_board() {
  static const CharucoBoardSpec board = [] {
    auto parsed = parse_charuco_board(shipped_charuco_board_json(), shipped_charuco_board_name());
    if (!parsed) throw std::logic_error(parsed.error().message);
    return parsed.value();
  }();
  return board;
}

}  // namespace lapsurgie::calibration
