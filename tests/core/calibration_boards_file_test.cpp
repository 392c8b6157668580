// The board definition files (boards.hpp): the shipped ones, their
// compiled-in copies, and the refusals of bad files word for word.
#include "core_test_paths.hpp"
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/sim/trainer_box.hpp"

namespace lapsurgie::calibration {
namespace {

using nlohmann::json;
using teleop::Arm;
namespace fs = std::filesystem;

fs::path resource(const char* name) { return fs::path(LAPSURGIE_CALIBRATION_RESOURCES) / name; }

json document(const char* name) {
  std::ifstream stream(resource(name));
  EXPECT_TRUE(stream) << resource(name);
  return json::parse(stream);
}

std::string trainer_refusal(const json& board) {
  const auto parsed = parse_trainer_board(board.dump(), "board.json");
  EXPECT_FALSE(parsed.has_value()) << board.dump();
  return parsed ? std::string() : parsed.error().message;
}

std::string charuco_refusal(const json& board) {
  const auto parsed = parse_charuco_board(board.dump(), "target.json");
  EXPECT_FALSE(parsed.has_value()) << board.dump();
  return parsed ? std::string() : parsed.error().message;
}

TEST(CalibrationBoardFiles, ShippedTrainerBoardIsTheSimulatorsLid) {
  const auto loaded = load_trainer_board(resource("trainer-board.json"));
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->source, resource("trainer-board.json").string());
  EXPECT_EQ(loaded->dictionary, "DICT_4X4_50");
  ASSERT_EQ(loaded->markers.size(), 8u);
  const double centres_mm[8][2] = {{-100, -105}, {0, -105}, {100, -105}, {-100, 105},
                                   {0, 105},     {100, 105}, {-100, 0},  {100, 0}};
  for (int i = 0; i < 8; ++i) {
    const BoardMarker& marker = loaded->markers[static_cast<std::size_t>(i)];
    EXPECT_EQ(marker.id, 10 + i);
    EXPECT_DOUBLE_EQ(marker.size, 0.030);
    EXPECT_DOUBLE_EQ(marker.board_p_center.x(), centres_mm[i][0] / 1000.0);
    EXPECT_DOUBLE_EQ(marker.board_p_center.y(), centres_mm[i][1] / 1000.0);
    EXPECT_EQ(marker.rotation, 0.0);
  }
  // Board frame = the lid centre with the base axes: the ports are the trainer box's.
  const sim::TrainerBox& box = sim::shipped_trainer_box();
  for (Arm arm : teleop::kArms) {
    EXPECT_LT((box.base_p_top_center + loaded->port(arm) - box.port(arm)).norm(), 1e-12)
        << teleop::to_string(arm);
  }
  const TrainerBoardSpec& shipped = shipped_trainer_board();
  EXPECT_EQ(shipped.source, "shipped trainer-board.json");
  ASSERT_EQ(shipped.markers.size(), loaded->markers.size());
  EXPECT_EQ(shipped.port(Arm::left), loaded->port(Arm::left));
  EXPECT_EQ(shipped.markers[7].board_p_center, loaded->markers[7].board_p_center);
}

TEST(CalibrationBoardFiles, ShippedCharucoTargetIsTheWristTarget) {
  const auto loaded = load_charuco_board(resource("charuco-target.json"));
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->dictionary, "DICT_4X4_50");
  EXPECT_EQ(loaded->squares_x, 5);
  EXPECT_EQ(loaded->squares_y, 4);
  EXPECT_DOUBLE_EQ(loaded->square_length, 0.006);
  EXPECT_DOUBLE_EQ(loaded->marker_length, 0.0045);
  EXPECT_EQ(loaded->first_marker_id, 0);
  EXPECT_EQ(loaded->marker_count(), 10);
  EXPECT_EQ(loaded->corner_count(), 12);
  const CharucoBoardSpec& shipped = shipped_charuco_board();
  EXPECT_EQ(shipped.source, "shipped charuco-target.json");
  EXPECT_EQ(shipped.squares_x, loaded->squares_x);
  EXPECT_EQ(shipped.square_length, loaded->square_length);
}

TEST(CalibrationBoardFiles, KnowsOpenCvsDictionaries) {
  EXPECT_TRUE(is_known_dictionary("DICT_4X4_50"));
  EXPECT_TRUE(is_known_dictionary("DICT_APRILTAG_36h11"));
  EXPECT_FALSE(is_known_dictionary("DICT_4X4_51"));
  EXPECT_FALSE(is_known_dictionary("dict_4x4_50"));
  EXPECT_EQ(dictionary_marker_count("DICT_4X4_50"), 50);
  EXPECT_EQ(dictionary_marker_count("DICT_ARUCO_ORIGINAL"), 1024);
  EXPECT_EQ(dictionary_marker_count("DICT_APRILTAG_16h5"), 30);
  EXPECT_EQ(dictionary_marker_count("nope"), 0);
}

TEST(CalibrationBoardFiles, TrainerBoardRefusalsNameTheKeyAndTheRule) {
  const json good = document("trainer-board.json");
  json bad = good;
  bad["markers"][2]["size_mm"] = -3;
  EXPECT_EQ(trainer_refusal(bad),
            "board.json: key 'markers[2].size_mm': must be a positive number in mm (got -3)");
  bad = good;
  bad["markers"][3]["id"] = 12;
  EXPECT_EQ(trainer_refusal(bad),
            "board.json: key 'markers[3].id': must be unique (got 12, the id of markers[2])");
  bad = good;
  bad["markers"][0]["id"] = 50;
  EXPECT_EQ(trainer_refusal(bad),
            "board.json: key 'markers[0].id': must be an id of DICT_4X4_50, an integer in [0, 49] "
            "(got 50)");
  bad = good;
  bad["markers"][1]["center_mm"] = {-80, -105};
  EXPECT_EQ(trainer_refusal(bad),
            "board.json: key 'markers[1].center_mm': must not overlap markers[0]: centres at "
            "least 30 mm apart (got 20 mm)");
  bad = good;
  bad["markers"][1]["center_mm"] = {1, 2, 3};
  EXPECT_EQ(trainer_refusal(bad),
            "board.json: key 'markers[1].center_mm': must be an array of 2 finite numbers in mm "
            "(got [1,2,3])");
  bad = good;
  bad["markers"][0]["colour"] = "black";
  EXPECT_EQ(trainer_refusal(bad),
            "board.json: key 'markers[0].colour': unknown key (allowed: id, size_mm, center_mm, "
            "rotation_deg)");
  bad = good;
  bad["ports_mm"].erase("right");
  EXPECT_EQ(trainer_refusal(bad),
            "board.json: key 'ports_mm.right': missing (every key is required)");
  bad = good;
  bad["dictionary"] = "DICT_4X4_51";
  EXPECT_EQ(trainer_refusal(bad),
            "board.json: key 'dictionary': must be an OpenCV predefined dictionary name like "
            "\"DICT_4X4_50\" (got \"DICT_4X4_51\")");
  bad = good;
  bad["kind"] = "charuco_board";
  EXPECT_EQ(trainer_refusal(bad),
            "board.json: key 'kind': must be \"trainer_board\" (got \"charuco_board\")");
  bad = good;
  bad["markers"] = json::array();
  EXPECT_EQ(trainer_refusal(bad), "board.json: key 'markers': must hold at least one marker (got [])");
  EXPECT_EQ(parse_trainer_board("{", "board.json").has_value(), false);
  const auto missing = load_trainer_board("/nonexistent/board.json");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/board.json"), std::string::npos);
}

TEST(CalibrationBoardFiles, CharucoRefusalsNameTheKeyAndTheRule) {
  const json good = document("charuco-target.json");
  json bad = good;
  bad["marker_mm"] = 6;
  EXPECT_EQ(charuco_refusal(bad),
            "target.json: key 'marker_mm': must be smaller than square_mm (6 mm) (got 6)");
  bad = good;
  bad["squares"] = {2, 4};
  EXPECT_EQ(charuco_refusal(bad),
            "target.json: key 'squares': must be [x, y], two integers in [3, 100] (got [2,4])");
  bad = good;
  bad["squares"] = {5.5, 4};
  EXPECT_EQ(charuco_refusal(bad),
            "target.json: key 'squares': must be [x, y], two integers in [3, 100] (got [5.5,4])");
  bad = good;
  bad["first_marker_id"] = 41;
  EXPECT_EQ(charuco_refusal(bad),
            "target.json: key 'first_marker_id': must be an integer in [0, 40]: the 10 markers' "
            "ids must exist in DICT_4X4_50 (50 ids) (got 41)");
  bad = good;
  bad["square_mm"] = "6";
  EXPECT_EQ(charuco_refusal(bad), "target.json: key 'square_mm': must be a number in mm (got string)");
  bad = good;
  bad.erase("marker_mm");
  EXPECT_EQ(charuco_refusal(bad), "target.json: key 'marker_mm': missing (every key is required)");
  bad = good;
  bad["squares"] = {100, 100};
  bad["first_marker_id"] = 0;
  EXPECT_EQ(charuco_refusal(bad),
            "target.json: key 'squares': the board's 5000 markers need more ids than DICT_4X4_50 "
            "has (50)");
}

}  // namespace
}  // namespace lapsurgie::calibration
