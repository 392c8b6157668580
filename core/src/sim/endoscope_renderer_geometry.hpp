#pragma once
// The renderer's scene as flat polygons in the endoscope frame `cam`: what
// is drawn, not how (private to core/sim/endoscope_renderer*.cpp).

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "lapsurgie/sim/endoscope_renderer.hpp"
#include "lapsurgie/sim/scene_snapshot.hpp"

namespace lapsurgie::sim::render {

inline constexpr int kMaxFaceVertices = 16;

/// Linear 0-255 colour of a surface under full light.
struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
};

/// Drawn in this order: the box's surfaces (seen from inside, or the lid and
/// outer walls from outside: they never overlap), then their pattern on top,
/// then the drop shadows on the floor, then the objects far to near.
enum class Layer : std::uint8_t { box = 0, box_pattern = 1, shadow = 2, object = 3 };

/// No anchor: the face is sorted on its own.
inline constexpr int kNoAnchor = -1;

/// A planar convex polygon.
struct Face {
  std::array<Eigen::Vector3d, kMaxFaceVertices> cam_p{};
  int count = 0;
  Eigen::Vector3d cam_normal = Eigen::Vector3d::UnitZ();  ///< the side it is seen from
  Rgb albedo;
  Layer layer = Layer::object;
  bool cull_back = true;  ///< part of a closed solid: invisible from behind
  /// Print on a sheet face (markers on the lid, on the target plate): the
  /// sheet's index (its own for the sheet). Printed faces take the sheet's
  /// depth and light, and are drawn right after it in `decal` order, so
  /// coplanar cells never mis-sort.
  int anchor = kNoAnchor;
  std::uint8_t decal = 0;
};

/// Builds faces in `cam` from base-frame geometry.
class FaceBuilder {
 public:
  FaceBuilder(std::vector<Face>& faces, const Eigen::Isometry3d& cam_T_base)
      : faces_(faces), cam_T_base_(cam_T_base) {}

  /// Returns the new face's index.
  int polygon(const Eigen::Vector3d* base_p, int count, const Eigen::Vector3d& base_normal,
              const Rgb& albedo, Layer layer, bool cull_back = true);
  /// Printed on face `anchor` at level `decal` (> 0).
  void decal(const Eigen::Vector3d* base_p, int count, int anchor, std::uint8_t decal,
             const Rgb& albedo);
  [[nodiscard]] int size() const { return static_cast<int>(faces_.size()); }
  [[nodiscard]] Face& face(int index) { return faces_[static_cast<std::size_t>(index)]; }
  int quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
           const Eigen::Vector3d& d, const Eigen::Vector3d& base_normal, const Rgb& albedo,
           Layer layer, bool cull_back = true);
  /// A closed-side cylinder from `a` to `b` with optional end caps.
  void cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, int sides,
                const Rgb& albedo, bool cap_a, bool cap_b);
  /// An annulus with a thickness (a ring).
  void annulus(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double inner_radius,
               double outer_radius, double thickness, int segments, const Rgb& albedo);
  /// A box of half extents `half` along the columns of `axes` (orthonormal).
  void cuboid(const Eigen::Vector3d& center, const Eigen::Matrix3d& axes,
              const Eigen::Vector3d& half, const Rgb& albedo);

 private:
  std::vector<Face>& faces_;
  const Eigen::Isometry3d& cam_T_base_;
};

/// Floor (checkered) and walls of the trainer box, seen from inside.
/// Returns the index of the floor's face (the shadows take its light).
int add_box_interior(FaceBuilder& builder, const TrainerBox& box);
/// The pegs, the straws and the rings where `scene` has them (or where the
/// box starts them when the snapshot has no task state).
void add_pegs_and_rings(FaceBuilder& builder, const SceneSnapshot& scene);

/// Where ring `i` / straw `i` is in `scene` (its pose, or its start pose).
Eigen::Isometry3d ring_pose(const SceneSnapshot& scene, std::size_t i);
struct StrawPose {
  Eigen::Vector3d center;
  Eigen::Vector3d axis;
};
StrawPose straw_pose(const SceneSnapshot& scene, std::size_t i);
/// Shaft from handle 2 to the tip, wrist segment, two jaws.
void add_instrument(FaceBuilder& builder, const ArmScene& arm, const InstrumentLook& look);

/// The jaws as add_instrument draws them: where each is hinged and the unit
/// direction it points in (base frame), side +1 and −1.
struct JawAxes {
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 2> along{};  ///< [0]: side +1 (tip +z), [1]: side −1
  std::array<Eigen::Vector3d, 2> across{};  ///< in the opening plane, away from the other jaw
};
JawAxes jaw_axes(const ArmScene& arm, const InstrumentLook& look);

/// Drop shadows (endoscope_renderer_shadows.cpp): what lies below the lid —
/// the shafts, wrists and jaws, the pegs, the straws and the rings — projected along
/// EndoscopeRenderer::base_shadow_direction() onto the floor and cut to it,
/// as flat Layer::shadow faces printed on `floor` (they take its light).
void add_shadows(FaceBuilder& builder, int floor, const SceneSnapshot& scene,
                 const InstrumentLook& look);

/// Faces add_* produce at most for this box (to reserve once), shadows included.
std::size_t max_face_count(const TrainerBox& box);
std::size_t max_shadow_count(const TrainerBox& box);

}  // namespace lapsurgie::sim::render
