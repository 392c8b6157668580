#pragma once
// The simulated endoscope image: both eyes of a SceneSnapshot, side by side
// (left eye in columns [0, eye_width), right eye after it), seen from the
// trainer box's base_T_cam through a StereoCamera — or, for the calibration,
// from its calibration camera (RenderContent). Flat-shaded polygons
// under a headlight (the endoscope carries its own light), drawn far to
// near (painter's algorithm) after the box's floor and walls, clipped at a
// near plane so that the shafts, which pass right by the lens, stay correct.
//
// What is drawn: the box interior (checkered floor, walls), the pegs
// (cylinders), the rings (annuli with a thickness), and per instrument its
// shaft from handle 2 through the port to the tool tip, then, beyond the
// tip frame along its x axis, the wrist segment and two jaws opened by
// `jaw` (the full opening angle) in the tip's x-z plane.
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
// apart: floor green, walls grey-green, pegs ivory, rings orange/cyan,
// instruments neutral metal grey (no chroma). The image is rendered in
// YUV 4:4:4 with BT.709 limited-range colours and subsampled into the
// caller's I420 image. The renderer's buffers are sized on the first frame
// and reused (OpenCV's fillConvexPoly still copies each polygon's vertices
// into a small vector of its own: ~700 small allocations a frame).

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
