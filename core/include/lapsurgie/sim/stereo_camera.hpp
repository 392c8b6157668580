#pragma once
// The simulated stereo endoscope: two identical pinhole eyes (no lens
// distortion). The left eye's optical frame is `cam` (architecture.md: x
// right, y down, z forward); the right eye is `cam` shifted by +baseline
// along cam x, so a point at depth z has the disparity
// u_left − u_right = fx · baseline / z. Pixel centres are at integer
// coordinates (OpenCV convention).
//
// The human-edited file (every key required except "note", unknown keys
// refused; the baseline in mm, everything else in px, Hz):
//
//   {
//     "note": "free text",
//     "eye_size_px": [1280, 720],          // per eye; even integers, 64-4096 × 64-4096
//     "fps": 60,                           // (0, 240] Hz
//     "focal_length_px": [914.0, 914.0],   // fx, fy > 0; horizontal FOV 1-170°
//     "principal_point_px": [639.5, 359.5],// cx, cy inside the eye image
//     "baseline_mm": 5.0                   // (0, 100] mm
//   }
//
// The default (kDefaultStereoCamera) is 1280×720 per eye at 60 fps, about
// 70° horizontal field of view, 5 mm baseline.

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <string_view>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::sim {

enum class Eye { left, right };

struct StereoCamera {
  int eye_width = 1280;   ///< px, even
  int eye_height = 720;   ///< px, even
  double fps = 60.0;      ///< Hz
  double fx = 914.0;      ///< px: 2·atan(640/914) ≈ 70° horizontal field of view
  double fy = 914.0;      ///< px
  double cx = 639.5;      ///< px
  double cy = 359.5;      ///< px
  double baseline = 0.005;  ///< m, left → right eye along cam x

  /// The eye's optical frame in `cam` (identity for the left eye).
  [[nodiscard]] Eigen::Isometry3d cam_T_eye(Eye eye) const;
  /// A point of `cam` in the eye's optical frame.
  [[nodiscard]] Eigen::Vector3d eye_point(Eye eye, const Eigen::Vector3d& cam_p) const;
  /// Pixel of a point of the eye's frame (z > 0), in that eye's image.
  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& eye_p) const;
  /// Pixel of a point of `cam` in the eye's own image (not side-by-side offset).
  [[nodiscard]] Eigen::Vector2d project(Eye eye, const Eigen::Vector3d& cam_p) const;
  /// Horizontal field of view, rad.
  [[nodiscard]] double horizontal_fov() const;
};

/// 1280×720 per eye, 60 fps, ~70° horizontal FOV, 5 mm baseline.
inline constexpr StereoCamera kDefaultStereoCamera{};

/// Why a camera is not usable: "key '<file key>': <rule> (got <value>)", the
/// key as the file spells it; empty when it is usable.
[[nodiscard]] std::string find_stereo_camera_violation(const StereoCamera& camera);

/// Parses the file form. `source` names the file in messages:
/// "<source>: key 'baseline_mm': must be a number in (0, 100] mm (got -1)".
Expected<StereoCamera> parse_stereo_camera(std::string_view json_text, std::string_view source);

/// Reads and parses a stereo camera file.
Expected<StereoCamera> load_stereo_camera(const std::filesystem::path& file);

/// The file form (parse_stereo_camera reads it back exactly), with a note when given.
std::string stereo_camera_to_json(const StereoCamera& camera, const std::string& note = {});

}  // namespace lapsurgie::sim
