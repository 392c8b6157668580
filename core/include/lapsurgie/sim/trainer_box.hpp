#pragma once
// The simulator's scene: a laparoscopy trainer box with its ports, pegs and
// rings, the endoscope pose and each arm's neutral tool-tip pose, in the
// humanoid's base frame, metres (schema: resources/trainer/README.md); for
// the calibration, the trainer board's frame on the lid (where its ArUco
// markers are printed) and the calibration camera (the humanoid's head
// stereo camera, outside the box, looking at the lid). The
// shipped box (resources/trainer/trainer-box.json) is compiled in and
// matches the default console configuration.

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/sim/stereo_camera.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::sim {

/// A vertical peg standing on the floor of the box.
struct Peg {
  Eigen::Vector3d base_p_foot = Eigen::Vector3d::Zero();  ///< centre of its foot, m
  double height = 0.0;                                     ///< m, along base +z
  double diameter = 0.0;                                   ///< m
};

/// A flat ring (annulus with a thickness), e.g. lying around a peg.
struct Ring {
  Eigen::Vector3d base_p_center = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d base_axis = Eigen::Vector3d::UnitZ();      ///< unit normal of its plane
  double inner_diameter = 0.0;                               ///< m
  double outer_diameter = 0.0;                               ///< m, > inner_diameter
  double thickness = 0.0;                                    ///< m, along the axis
};

/// A straw lying on the floor under a ring (the paper's grasping clearance):
/// a horizontal cylinder the ring rests on; a tool tip can push it along.
struct Straw {
  Eigen::Vector3d base_p_center = Eigen::Vector3d::Zero();  ///< centre of its axis, m
  Eigen::Vector3d base_axis = Eigen::Vector3d::UnitY();      ///< unit, horizontal
  double length = 0.0;                                       ///< m
  double diameter = 0.0;                                     ///< m
};

/// Most rings and straws a box may hold: the scene snapshot carries their
/// poses in fixed arrays of this size (no allocation per snapshot).
inline constexpr std::size_t kMaxRings = 8;
inline constexpr std::size_t kMaxStraws = 8;

/// The static stereo camera the RCM calibration looks at the lid with.
struct CalibrationCamera {
  Eigen::Isometry3d base_T_cam = Eigen::Isometry3d::Identity();  ///< left eye's optical frame (OpenCV)
  StereoCamera camera;
};

struct TrainerBox {
  std::string source;  ///< file it came from (or the shipped name), for messages
  std::string note;
  Eigen::Vector3d base_p_top_center = Eigen::Vector3d::Zero();  ///< centre of the lid, m
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< x depth, y width, z height, m; floor below the lid
  std::array<Eigen::Vector3d, 2> base_p_port{};    ///< instrument ports (RCM), by teleop::index_of(arm)
  Eigen::Vector3d base_p_camera_port = Eigen::Vector3d::Zero();
  std::vector<Peg> pegs;
  std::vector<Ring> rings;    ///< their start poses (at most kMaxRings)
  std::vector<Straw> straws;  ///< their start poses (at most kMaxStraws), optional key
  Eigen::Isometry3d base_T_cam = Eigen::Isometry3d::Identity();  ///< endoscope optical frame (OpenCV)
  std::array<Eigen::Isometry3d, 2> base_T_tt_neutral{Eigen::Isometry3d::Identity(),
                                                     Eigen::Isometry3d::Identity()};
  /// The trainer board's frame (calibration/boards.hpp): markers and ports
  /// are defined in it; z out of the lid.
  Eigen::Isometry3d base_T_board = Eigen::Isometry3d::Identity();
  CalibrationCamera calibration_camera;

  [[nodiscard]] const Eigen::Vector3d& port(teleop::Arm arm) const {
    return base_p_port[teleop::index_of(arm)];
  }
  [[nodiscard]] const Eigen::Isometry3d& neutral_tip(teleop::Arm arm) const {
    return base_T_tt_neutral[teleop::index_of(arm)];
  }
  /// z of the box floor: the lid minus the height.
  [[nodiscard]] double floor_z() const { return base_p_top_center.z() - size.z(); }
};

/// Parses a trainer-box document. `source` names the file in messages:
/// "<source>: key 'pegs[1].height': must be a positive number in m (got -0.04)".
/// Every key is required except "note" and "straws"; unknown keys are refused.
Expected<TrainerBox> parse_trainer_box(std::string_view json_text, std::string_view source);

/// Reads and parses a trainer-box file.
Expected<TrainerBox> load_trainer_box(const std::filesystem::path& file);

/// The shipped trainer box (compiled in from resources/trainer/trainer-box.json).
const TrainerBox& shipped_trainer_box();

}  // namespace lapsurgie::sim
