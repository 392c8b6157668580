// Drop shadows on the trainer box's floor (endoscope_renderer_geometry.hpp):
// each solid below the lid is projected along the shadow light onto the
// floor plane, its projected points' convex hull is cut to the floor's
// rectangle and printed on the floor face as one flat polygon.
#include <algorithm>
#include <array>
#include <cmath>

#include "endoscope_renderer_geometry.hpp"

namespace lapsurgie::sim::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Dark floor green: still green (chroma), darker than either checker tile.
constexpr Rgb kShadow{14.0, 44.0, 24.0};
constexpr int kRimPoints = 6;           // per end of a projected cylinder
constexpr int kRingShadowSegments = 12;  // pieces of a ring's shadow
constexpr int kMaxHull = 2 * kRimPoints;
static_assert(kMaxHull + 4 <= kMaxFaceVertices, "a hull cut by the floor's four sides must fit a face");

using Points = std::array<Eigen::Vector2d, kMaxFaceVertices>;

// Where the shadows fall: points projected onto the floor, cut to it.
class ShadowCaster {
 public:
  ShadowCaster(FaceBuilder& builder, int floor, const TrainerBox& box)
      : builder_(builder), floor_(floor), floor_z_(box.floor_z()), lid_z_(box.base_p_top_center.z()),
        light_(EndoscopeRenderer::base_shadow_direction()) {
    low_ = box.base_p_top_center.head<2>() - 0.5 * box.size.head<2>();
    high_ = box.base_p_top_center.head<2>() + 0.5 * box.size.head<2>();
  }

  void add(const Eigen::Vector3d& base_p) {
    if (count_ >= kMaxHull || !(base_p.z() >= floor_z_ - 1e-6) || !base_p.allFinite()) return;
    const double t = std::min(0.0, floor_z_ - base_p.z()) / light_.z();  // ≥ 0: light_.z() < 0
    points_[static_cast<std::size_t>(count_++)] = (base_p + t * light_).head<2>();
  }

  // The points of a circle of `radius` about `axis` at `center`.
  void rim(const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double radius) {
    const Eigen::Vector3d helper =
        std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d u = axis.cross(helper).normalized();
    const Eigen::Vector3d v = axis.cross(u);
    for (int i = 0; i < kRimPoints; ++i) {
      const double angle = 2.0 * kPi * i / kRimPoints;
      add(center + radius * (std::cos(angle) * u + std::sin(angle) * v));
    }
  }

  // The part of the cylinder a → b below the lid.
  void cylinder(Eigen::Vector3d a, Eigen::Vector3d b, double radius) {
    if (a.z() > b.z()) std::swap(a, b);  // a is the lower end
    if (!(a.z() < lid_z_) || !((b - a).norm() > 1e-9)) return;
    if (b.z() > lid_z_) b = a + (b - a) * ((lid_z_ - a.z()) / (b.z() - a.z()));
    const Eigen::Vector3d axis = (b - a).normalized();
    rim(a, axis, radius);
    rim(b, axis, radius);
    flush();
  }

  // Emits the hull of the points added since the last flush, cut to the floor.
  void flush() {
    const int n = hull();
    count_ = 0;
    if (n < 3) return;
    Points cut{};
    const int m = cut_to_floor(n, cut);
    if (m < 3) return;
    std::array<Eigen::Vector3d, kMaxFaceVertices> base_p{};
    for (int i = 0; i < m; ++i) {
      const Eigen::Vector2d& q = cut[static_cast<std::size_t>(i)];
      base_p[static_cast<std::size_t>(i)] = Eigen::Vector3d(q.x(), q.y(), floor_z_);
    }
    const int index =
        builder_.polygon(base_p.data(), m, Eigen::Vector3d::UnitZ(), kShadow, Layer::shadow, false);
    builder_.face(index).anchor = floor_;  // the floor's light and depth: one flat shade
  }

 private:
  // Andrew's monotone chain on points_[0, count_): the hull, counter-clockwise,
  // into points_; returns its size.
  int hull() {
    const int n = count_;
    if (n < 3) return n;
    std::sort(points_.begin(), points_.begin() + n, [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
    };
    std::array<Eigen::Vector2d, 2 * kMaxHull + 2> h{};
    int k = 0;
    for (int i = 0; i < n; ++i) {  // lower hull
      const Eigen::Vector2d& p = points_[static_cast<std::size_t>(i)];
      while (k >= 2 && cross(h[static_cast<std::size_t>(k - 2)], h[static_cast<std::size_t>(k - 1)], p) <= 0.0) --k;
      h[static_cast<std::size_t>(k++)] = p;
    }
    for (int i = n - 2, lower = k + 1; i >= 0; --i) {  // upper hull
      const Eigen::Vector2d& p = points_[static_cast<std::size_t>(i)];
      while (k >= lower && cross(h[static_cast<std::size_t>(k - 2)], h[static_cast<std::size_t>(k - 1)], p) <= 0.0) --k;
      h[static_cast<std::size_t>(k++)] = p;
    }
    const int size = std::min(k - 1, kMaxHull);  // the last point repeats the first
    std::copy_n(h.begin(), size, points_.begin());
    return size;
  }

  // Sutherland–Hodgman against the floor's four sides.
  int cut_to_floor(int n, Points& out) const {
    Points in{};
    std::copy_n(points_.begin(), n, in.begin());
    for (int side = 0; side < 4; ++side) {
      const int axis = side / 2;
      const double sign = side % 2 == 0 ? 1.0 : -1.0;  // inside: sign·(p − bound) ≥ 0
      const double bound = side % 2 == 0 ? low_[axis] : high_[axis];
      int m = 0;
      for (int i = 0; i < n && m < kMaxFaceVertices - 1; ++i) {
        const Eigen::Vector2d& a = in[static_cast<std::size_t>(i)];
        const Eigen::Vector2d& b = in[static_cast<std::size_t>((i + 1) % n)];
        const double da = sign * (a[axis] - bound);
        const double db = sign * (b[axis] - bound);
        if (da >= 0.0) out[static_cast<std::size_t>(m++)] = a;
        if ((da >= 0.0) != (db >= 0.0)) out[static_cast<std::size_t>(m++)] = a + (b - a) * (da / (da - db));
      }
      n = m;
      if (n < 3) return 0;
      in = out;
    }
    return n;
  }

  FaceBuilder& builder_;
  int floor_;
  double floor_z_;
  double lid_z_;
  Eigen::Vector3d light_;
  Eigen::Vector2d low_;
  Eigen::Vector2d high_;
  Points points_{};
  int count_ = 0;
};

void cast_instrument(ShadowCaster& caster, const ArmScene& arm, const InstrumentLook& look) {
  const Eigen::Vector3d h2 = arm.base_T_shaft.translation();
  const Eigen::Vector3d tip = arm.base_T_tt.translation();
  if (!((tip - h2).norm() > 1e-6) || !tip.allFinite() || !h2.allFinite()) return;  // as add_instrument
  const double radius = 0.5 * look.shaft_diameter;
  caster.cylinder(h2, tip, radius);
  const JawAxes jaws = jaw_axes(arm, look);
  caster.cylinder(tip, jaws.pivot, 0.9 * radius);
  const Eigen::Vector3d& normal = arm.base_T_tt.linear().col(1);
  for (std::size_t k = 0; k < 2; ++k) {  // a jaw's eight corners
    for (const double l : {0.0, look.jaw_length}) {
      for (const double t : {0.0, look.jaw_thickness}) {
        for (const double w : {-0.5, 0.5}) {
          caster.add(jaws.pivot + l * jaws.along[k] + t * jaws.across[k] + w * look.jaw_width * normal);
        }
      }
    }
    caster.flush();
  }
}

}  // namespace

void add_shadows(FaceBuilder& builder, int floor, const SceneSnapshot& scene, const InstrumentLook& look) {
  const TrainerBox& box = *scene.box;
  ShadowCaster caster(builder, floor, box);
  for (const Peg& peg : box.pegs) {
    caster.cylinder(peg.base_p_foot, peg.base_p_foot + peg.height * Eigen::Vector3d::UnitZ(),
                    0.5 * peg.diameter);
  }
  for (std::size_t s = 0; s < box.straws.size(); ++s) {
    const StrawPose pose = straw_pose(scene, s);
    const Eigen::Vector3d half = 0.5 * box.straws[s].length * pose.axis;
    caster.cylinder(pose.center - half, pose.center + half, 0.5 * box.straws[s].diameter);
  }
  for (std::size_t r = 0; r < box.rings.size(); ++r) {  // pieces of the annulus, each convex
    const Ring& ring = box.rings[r];
    const Eigen::Isometry3d pose = ring_pose(scene, r);
    const Eigen::Vector3d axis = pose.linear().col(2);
    const Eigen::Vector3d u = pose.linear().col(0);
    const Eigen::Vector3d v = pose.linear().col(1);
    for (int i = 0; i < kRingShadowSegments; ++i) {
      for (const int edge : {i, i + 1}) {
        const double angle = 2.0 * kPi * edge / kRingShadowSegments;
        const Eigen::Vector3d radial = std::cos(angle) * u + std::sin(angle) * v;
        for (const double r_edge : {0.5 * ring.inner_diameter, 0.5 * ring.outer_diameter}) {
          for (const double h : {-0.5, 0.5}) {
            caster.add(pose.translation() + r_edge * radial + h * ring.thickness * axis);
          }
        }
      }
      caster.flush();
    }
  }
  for (const ArmScene& arm : scene.arms) cast_instrument(caster, arm, look);
}

std::size_t max_shadow_count(const TrainerBox& box) {
  const std::size_t per_instrument = 2 + 2;  // shaft, wrist, two jaws
  return box.pegs.size() + box.straws.size() + box.rings.size() * kRingShadowSegments +
         2 * per_instrument;
}

}  // namespace lapsurgie::sim::render
