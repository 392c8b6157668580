#pragma once
// The simulated endoscope image: both eyes of a SceneSnapshot, side by side
// (left eye in columns [0, eye_width), right eye after it), seen from the
// trainer box's base_T_cam through a StereoCamera — or, for the calibration,
// from its calibration camera (RenderContent). Flat polygons drawn far to
// near (painter's algorithm) after the box's floor and walls, clipped at a
// near plane so that the shafts, which pass right by the lens, stay correct.
//
// Where the endoscope is (the shipped box, resources/trainer/README.md): a
// 30° laparoscope in its own port on the lid's midline, 0.05 m behind the
// instrument ports (base_p_camera_port (0.30, 0, −0.10) m, base = G1 pelvis,
// x forward, y left, z up). Its shaft goes in 15 mm, leaning 5° from
// vertical towards the robot, and the optic looks 30° off the shaft towards
// the far side of the box: the optical axis (cam z) points forward and down,
// 65° below the horizontal, at the pegs; image right (cam x) is the robot's
// right (base −y), image up is forward and up, so the instruments come in
// from the upper left and upper right of the picture with the pegs and
// rings below them. base_T_cam is the left eye, 2.5 mm left of the midline,
// so a 5 mm stereo pair is centred on it.
//
// Shading inside the box: each polygon is one flat colour, its albedo times
// the light of the endoscope's own lamp at the lens (a headlight): an
// ambient quarter plus Lambert's cosine between the polygon's normal and
// the ray to the lens, falling off as 1/distance (full at 0.16 m, held
// within 0.5–1.25 of that, so near parts do not wash out). Facing
// the lens a face is lit fully, at a grazing angle it keeps the ambient
// quarter, so cylinders and boxes read as solids. The floor carries drop
// shadows: what lies below the lid (shafts, wrists, jaws, pegs, straws,
// rings) is
// projected along base_shadow_direction() — a lamp high above the far side
// of the box, which the lid has not got in reality but which shows how high
// a tip is above the floor — onto the floor plane, cut to the floor, and
// drawn as flat dark green after the floor's pattern and before any object.
// Outside the box (calibration camera) a room light from above, no shadows.
//
// What is drawn: the box interior (checkered floor, walls), the shadows,
// the pegs (cylinders), the straws (thin cylinders lying on the floor) and
// the rings (annuli with a thickness) where the snapshot's task has them
// (SceneSnapshot::rings/straws; a snapshot without task state shows them
// where the trainer box starts them), and per
// instrument its shaft from handle 2 through the port to the tool tip, then,
// beyond the tip frame along its x axis, the wrist segment and two jaws
// opened by `jaw` (the full opening angle, symmetric about the tip's x axis)
// in the tip's x-z plane.
//
// The calibration camera's view (outside the box, room light from above):
// the box's outer walls and its opaque lid with the trainer board printed on
// it (white quiet zones, black ArUco markers, the ports as dark discs; the
// lid and its print are a background layer drawn first, the print in a
// fixed order on the lid, so coplanar cells never mis-sort), then the
// instruments and hands above the lid (anything below it is cut off). With
// tip_target, the ChArUco plate rigid with the right tip frame
// (calibration_targets.hpp) is drawn in either view, sorted as one object
// with its print.
//
// Colours are chosen so that a test (or a person) can tell the parts
// apart: floor green (shadows darker green), walls grey-green, pegs ivory,
// straws pink, rings orange/cyan, and only the instrument neutral grey (no chroma): a
// metal shaft, a darker wrist, brighter jaws. Inside the box every other
// surface (but the tip target's black-and-white print) keeps a chroma of at
// least a fifth of its luma above black, so no shade of it reads neutral.
// The image is rendered in YUV 4:4:4 with BT.709
// limited-range colours and subsampled into the caller's I420 image. The
// renderer's buffers are sized on the first frame and reused (OpenCV's
// fillConvexPoly still copies each polygon's vertices into a small vector of
// its own: ~700 small allocations a frame).

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>

#include "lapsurgie/sim/scene_snapshot.hpp"
#include "lapsurgie/sim/stereo_camera.hpp"
#include "lapsurgie/video/image_planes.hpp"

namespace lapsurgie::sim {

/// Sizes of the drawn instrument (m); the kinematic model has no such parts.
struct InstrumentLook {
  double shaft_diameter = 0.008;  ///< ArtiSential: 8 mm
  double wrist_length = 0.008;    ///< tip frame → jaw pivot
  double jaw_length = 0.014;
  double jaw_width = 0.0035;
  double jaw_thickness = 0.0025;
};

/// Where the image is seen from.
enum class Viewpoint {
  endoscope,           ///< the box's base_T_cam, inside the box
  calibration_camera,  ///< the box's calibration_camera.base_T_cam, outside, at the lid
};

/// What a renderer draws.
struct RenderContent {
  Viewpoint viewpoint = Viewpoint::endoscope;
  bool tip_target = false;  ///< the ChArUco target on the right tip
};

class EndoscopeRenderer {
 public:
  static constexpr double kNearPlane = 0.005;  ///< m in front of each eye

  /// Unit direction the drop shadows are cast along, base frame: down, a
  /// little towards the robot and to its left (from a lamp high above the
  /// far right of the box).
  [[nodiscard]] static Eigen::Vector3d base_shadow_direction();

  /// `camera` is the viewpoint's: the endoscope's, or the box's
  /// calibration_camera.camera.
  explicit EndoscopeRenderer(const StereoCamera& camera, const InstrumentLook& look = {},
                             const RenderContent& content = {});
  ~EndoscopeRenderer();
  EndoscopeRenderer(const EndoscopeRenderer&) = delete;
  EndoscopeRenderer& operator=(const EndoscopeRenderer&) = delete;
  EndoscopeRenderer(EndoscopeRenderer&&) noexcept;
  EndoscopeRenderer& operator=(EndoscopeRenderer&&) noexcept;

  /// Renders `scene` into `image`, which must be 2·eye_width × eye_height.
  /// Returns false, writing nothing, when the size does not match or the
  /// scene has no trainer box.
  bool render(const SceneSnapshot& scene, const video::I420View& image);

  [[nodiscard]] const StereoCamera& camera() const;
  [[nodiscard]] const RenderContent& content() const;
  [[nodiscard]] int image_width() const;   ///< 2·eye_width
  [[nodiscard]] int image_height() const;  ///< eye_height
  /// Polygons drawn in the last render (both eyes), for diagnostics.
  [[nodiscard]] std::uint64_t last_polygon_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Owns an I420 image (contiguous: Y, then U, then V, strides = widths).
class I420Image {
 public:
  I420Image(int width, int height);
  [[nodiscard]] video::I420View view();
  [[nodiscard]] video::ConstI420View view() const;
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

 private:
  int width_;
  int height_;
  std::unique_ptr<std::uint8_t[]> pixels_;
};

}  // namespace lapsurgie::sim
