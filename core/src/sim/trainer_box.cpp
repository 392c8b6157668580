#include "lapsurgie/sim/trainer_box.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "../io/json_rules.hpp"
#include "lapsurgie/io/json_document.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/sim/shipped_trainer_box.hpp"
#include "stereo_camera_json.hpp"

namespace lapsurgie::sim {
namespace {

using io::rules::check_object;
using io::rules::describe;
using io::rules::element;
using io::rules::join;
using nlohmann::json;

// Every position is in the robot base frame: beyond this it is a unit error.
constexpr double kBound = io::rules::kBaseFrameBound;
constexpr const char* kBase = "the robot base";

std::vector<Peg> read_pegs(const json& document) {
  std::vector<Peg> pegs;
  const json& items = io::rules::array(document, "", "pegs");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string path = element("pegs", i);
    check_object(items[i], path, {"base", "height", "diameter"});
    Peg peg;
    peg.base_p_foot = io::rules::bounded_point(items[i], path, "base", kBound, kBase);
    peg.height = io::rules::positive_number(items[i], path, "height", "m");
    peg.diameter = io::rules::positive_number(items[i], path, "diameter", "m");
    pegs.push_back(peg);
  }
  return pegs;
}

std::vector<Ring> read_rings(const json& document) {
  std::vector<Ring> rings;
  const json& items = io::rules::array(document, "", "rings");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string path = element("rings", i);
    check_object(items[i], path,
                 {"center", "axis", "inner_diameter", "outer_diameter", "thickness"});
    Ring ring;
    ring.base_p_center = io::rules::bounded_point(items[i], path, "center", kBound, kBase);
    ring.base_axis = io::rules::direction(items[i], path, "axis");
    ring.inner_diameter = io::rules::positive_number(items[i], path, "inner_diameter", "m");
    ring.outer_diameter = io::rules::positive_number(items[i], path, "outer_diameter", "m");
    if (!(ring.outer_diameter > ring.inner_diameter)) {
      io::rules::refuse(join(path, "outer_diameter"),
                     "must be larger than inner_diameter (" + describe(ring.inner_diameter) +
                         " m) (got " + describe(ring.outer_diameter) + ")");
    }
    ring.thickness = io::rules::positive_number(items[i], path, "thickness", "m");
    rings.push_back(ring);
  }
  if (rings.size() > kMaxRings) {
    io::rules::refuse("rings", "must hold at most " + std::to_string(kMaxRings) + " rings (got " +
                                   std::to_string(rings.size()) + ")");
  }
  return rings;
}

// Optional: a box without straws has its rings lying on the floor.
std::vector<Straw> read_straws(const json& document) {
  std::vector<Straw> straws;
  if (!document.contains("straws")) return straws;
  const json& items = io::rules::array(document, "", "straws");
  if (items.size() > kMaxStraws) {
    io::rules::refuse("straws", "must hold at most " + std::to_string(kMaxStraws) + " straws (got " +
                                    std::to_string(items.size()) + ")");
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string path = element("straws", i);
    check_object(items[i], path, {"center", "axis", "length", "diameter"});
    Straw straw;
    straw.base_p_center = io::rules::bounded_point(items[i], path, "center", kBound, kBase);
    straw.base_axis = io::rules::direction(items[i], path, "axis");
    if (std::abs(straw.base_axis.z()) > 1e-6) {
      io::rules::refuse(join(path, "axis"), "must be horizontal: it lies on the floor (got z = " +
                                                describe(straw.base_axis.z()) + " after normalising)");
    }
    straw.base_axis.z() = 0.0;
    straw.base_axis.normalize();
    straw.length = io::rules::positive_number(items[i], path, "length", "m");
    straw.diameter = io::rules::positive_number(items[i], path, "diameter", "m");
    straws.push_back(straw);
  }
  return straws;
}

TrainerBox box_from_json(const json& document) {
  check_object(document, "",
               {"box", "ports", "pegs", "rings", "base_T_cam", "neutral_tips", "board",
                "calibration_camera"},
               {"note", "straws"});
  TrainerBox out;
  io::rules::optional_string(document, "", "note");
  if (document.contains("note")) out.note = document.at("note").get<std::string>();

  check_object(document.at("box"), "box", {"top_center", "size"});
  out.base_p_top_center = io::rules::bounded_point(document.at("box"), "box", "top_center", kBound, kBase);
  out.size = io::rules::positive_size(document.at("box"), "box", "size");

  const json& ports = document.at("ports");
  check_object(ports, "ports", {"left", "right", "camera"});
  const json& tips = document.at("neutral_tips");
  check_object(tips, "neutral_tips", {"left", "right"});
  for (teleop::Arm arm : teleop::kArms) {
    const std::string name(teleop::to_string(arm));
    out.base_p_port[teleop::index_of(arm)] =
        io::rules::bounded_point(ports, "ports", name.c_str(), kBound, kBase);
    out.base_T_tt_neutral[teleop::index_of(arm)] =
        io::rules::bounded_pose(tips, "neutral_tips", name.c_str(), kBound, kBase);
  }
  out.base_p_camera_port = io::rules::bounded_point(ports, "ports", "camera", kBound, kBase);
  out.pegs = read_pegs(document);
  out.rings = read_rings(document);
  out.straws = read_straws(document);
  for (std::size_t i = 0; i < out.straws.size(); ++i) {
    const Straw& straw = out.straws[i];
    const double lying = out.floor_z() + 0.5 * straw.diameter;
    if (std::abs(straw.base_p_center.z() - lying) > 1e-6) {
      io::rules::refuse(join(element("straws", i), "center"),
                        "must lie on the floor: z = floor + diameter / 2 = " + describe(lying) +
                            " m (got " + describe(straw.base_p_center.z()) + ")");
    }
  }
  out.base_T_cam = io::rules::bounded_pose(document, "", "base_T_cam", kBound, kBase);

  check_object(document.at("board"), "board", {"base_T_board"});
  out.base_T_board = io::rules::bounded_pose(document.at("board"), "board", "base_T_board", kBound, kBase);
  const json& calibration = document.at("calibration_camera");
  check_object(calibration, "calibration_camera", {"base_T_cam", "camera"});
  out.calibration_camera.base_T_cam =
      io::rules::bounded_pose(calibration, "calibration_camera", "base_T_cam", kBound, kBase);
  out.calibration_camera.camera =
      stereo_camera_from_json(calibration.at("camera"), "calibration_camera.camera");
  return out;
}

}  // namespace

Expected<TrainerBox> parse_trainer_box(std::string_view json_text, std::string_view source) {
  const auto parsed = io::parse_json_document(json_text, source);
  if (!parsed) return parsed.error();
  try {
    TrainerBox box = box_from_json(parsed.value());
    box.source = std::string(source);
    return box;
  } catch (const std::exception& error) {
    return Error{std::string(source) + ": " + error.what()};
  }
}

Expected<TrainerBox> load_trainer_box(const std::filesystem::path& file) {
  const auto text = io::read_text_file(file);
  if (!text) return text.error();
  return parse_trainer_box(*text, file.string());
}

const TrainerBox& shipped_trainer_box() {
  // The shipped file is checked by the tests; failing here is a build defect.
  static const TrainerBox box = [] {
    auto parsed = parse_trainer_box(shipped_trainer_box_json(), shipped_trainer_box_name());
    if (!parsed) throw std::logic_error(parsed.error().message);
    return parsed.value();
  }();
  return box;
}

}  // namespace lapsurgie::sim
