#include "endoscope_renderer_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace lapsurgie::sim::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Colours a person (and a test) can tell apart under any light: every
// surface but the instrument keeps a chroma of at least a fifth of its luma
// above black (|U − 128| or |V − 128| ≥ 0.2·(Y − 16), shading scales both),
// so only the instrument reads neutral grey, whatever its shade.
constexpr Rgb kFloorDark{38.0, 105.0, 58.0};
constexpr Rgb kFloorLight{58.0, 140.0, 80.0};
constexpr Rgb kWall{70.0, 125.0, 95.0};
constexpr Rgb kWallBand{58.0, 105.0, 80.0};
constexpr Rgb kPeg{245.0, 215.0, 135.0};  // ivory
constexpr std::array<Rgb, 2> kRingColours{Rgb{240.0, 120.0, 30.0}, Rgb{40.0, 170.0, 215.0}};
constexpr Rgb kStraw{225.0, 95.0, 170.0};  // pink: neither floor, peg nor ring
// The instrument is neutral (no chroma): a metal shaft, a darker wrist joint,
// bright polished jaws.
constexpr Rgb kShaft{150.0, 150.0, 150.0};
constexpr Rgb kWrist{88.0, 88.0, 88.0};
constexpr Rgb kJaw{195.0, 195.0, 195.0};

constexpr double kTile = 0.02;          // m, floor checker and wall tiles
constexpr int kPegSides = 16;
constexpr int kRingSegments = 24;
constexpr int kStrawSides = 10;
constexpr int kShaftSides = 12;
constexpr double kShaftSegment = 0.01;  // m: short pieces keep the depth order right
constexpr int kMaxShaftSegments = 100;

// Two unit vectors perpendicular to `axis` and to each other.
void perpendiculars(const Eigen::Vector3d& axis, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  const Eigen::Vector3d helper =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  u = axis.cross(helper).normalized();
  v = axis.cross(u);
}

int tiles_along(double length) { return std::max(1, static_cast<int>(std::ceil(length / kTile))); }

// A rectangle origin + [0, 1]·du + [0, 1]·dv in colour `base`, with every
// other tile (checker) or every other band along dv (bands) in `pattern`:
// one large polygon and half the tiles on top, fewer polygons to fill.
void patterned(FaceBuilder& builder, const Eigen::Vector3d& origin, const Eigen::Vector3d& du,
               const Eigen::Vector3d& dv, const Eigen::Vector3d& normal, const Rgb& base,
               const Rgb& pattern, bool checker) {
  builder.quad(origin, origin + du, origin + du + dv, origin + dv, normal, base, Layer::box);
  const int nu = checker ? tiles_along(du.norm()) : 1;
  const int nv = tiles_along(dv.norm());
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      if ((checker ? i + j : j) % 2 == 0) continue;
      const Eigen::Vector3d p00 = origin + du * (double(i) / nu) + dv * (double(j) / nv);
      const Eigen::Vector3d p10 = origin + du * (double(i + 1) / nu) + dv * (double(j) / nv);
      const Eigen::Vector3d p11 = origin + du * (double(i + 1) / nu) + dv * (double(j + 1) / nv);
      const Eigen::Vector3d p01 = origin + du * (double(i) / nu) + dv * (double(j + 1) / nv);
      builder.quad(p00, p10, p11, p01, normal, pattern, Layer::box_pattern);
    }
  }
}

}  // namespace

int FaceBuilder::polygon(const Eigen::Vector3d* base_p, int count,
                         const Eigen::Vector3d& base_normal, const Rgb& albedo, Layer layer,
                         bool cull_back) {
  Face& face = faces_.emplace_back();
  face.count = std::min(count, kMaxFaceVertices);
  for (int i = 0; i < face.count; ++i) {
    face.cam_p[static_cast<std::size_t>(i)] = cam_T_base_ * base_p[i];
  }
  face.cam_normal = cam_T_base_.linear() * base_normal;
  face.albedo = albedo;
  face.layer = layer;
  face.cull_back = cull_back;
  return static_cast<int>(faces_.size()) - 1;
}

void FaceBuilder::decal(const Eigen::Vector3d* base_p, int count, int anchor,
                        std::uint8_t decal, const Rgb& albedo) {
  const Face& sheet = faces_[static_cast<std::size_t>(anchor)];
  const Layer layer = sheet.layer;
  const bool cull_back = sheet.cull_back;
  const Eigen::Vector3d base_normal = cam_T_base_.linear().transpose() * sheet.cam_normal;
  Face& face = faces_[static_cast<std::size_t>(polygon(base_p, count, base_normal, albedo, layer,
                                                       cull_back))];
  face.anchor = anchor;
  face.decal = decal;
}

int FaceBuilder::quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const Eigen::Vector3d& d, const Eigen::Vector3d& base_normal,
                      const Rgb& albedo, Layer layer, bool cull_back) {
  const std::array<Eigen::Vector3d, 4> corners{a, b, c, d};
  return polygon(corners.data(), 4, base_normal, albedo, layer, cull_back);
}

void FaceBuilder::cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                           int sides, const Rgb& albedo, bool cap_a, bool cap_b) {
  const Eigen::Vector3d axis = (b - a).normalized();
  Eigen::Vector3d u;
  Eigen::Vector3d v;
  perpendiculars(axis, u, v);
  sides = std::clamp(sides, 3, kMaxFaceVertices);
  std::array<Eigen::Vector3d, kMaxFaceVertices> rim_a{};
  std::array<Eigen::Vector3d, kMaxFaceVertices> rim_b{};
  for (int i = 0; i < sides; ++i) {
    const double angle = 2.0 * kPi * i / sides;
    const Eigen::Vector3d radial = u * std::cos(angle) + v * std::sin(angle);
    rim_a[static_cast<std::size_t>(i)] = a + radius * radial;
    rim_b[static_cast<std::size_t>(i)] = b + radius * radial;
  }
  for (int i = 0; i < sides; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto next = static_cast<std::size_t>((i + 1) % sides);
    const double mid = 2.0 * kPi * (i + 0.5) / sides;
    quad(rim_a[k], rim_a[next], rim_b[next], rim_b[k], u * std::cos(mid) + v * std::sin(mid),
         albedo, Layer::object);
  }
  if (cap_a) polygon(rim_a.data(), sides, -axis, albedo, Layer::object);
  if (cap_b) polygon(rim_b.data(), sides, axis, albedo, Layer::object);
}

void FaceBuilder::annulus(const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
                          double inner_radius, double outer_radius, double thickness,
                          int segments, const Rgb& albedo) {
  Eigen::Vector3d u;
  Eigen::Vector3d v;
  perpendiculars(axis, u, v);
  const Eigen::Vector3d top = center + 0.5 * thickness * axis;
  const Eigen::Vector3d bottom = center - 0.5 * thickness * axis;
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2.0 * kPi * i / segments;
    const double a1 = 2.0 * kPi * (i + 1) / segments;
    const double mid = 0.5 * (a0 + a1);
    const Eigen::Vector3d r0 = u * std::cos(a0) + v * std::sin(a0);
    const Eigen::Vector3d r1 = u * std::cos(a1) + v * std::sin(a1);
    const Eigen::Vector3d radial = u * std::cos(mid) + v * std::sin(mid);
    quad(top + inner_radius * r0, top + outer_radius * r0, top + outer_radius * r1,
         top + inner_radius * r1, axis, albedo, Layer::object);
    quad(bottom + inner_radius * r0, bottom + inner_radius * r1, bottom + outer_radius * r1,
         bottom + outer_radius * r0, -axis, albedo, Layer::object);
    quad(bottom + outer_radius * r0, bottom + outer_radius * r1, top + outer_radius * r1,
         top + outer_radius * r0, radial, albedo, Layer::object);
    quad(bottom + inner_radius * r0, top + inner_radius * r0, top + inner_radius * r1,
         bottom + inner_radius * r1, -radial, albedo, Layer::object);
  }
}

void FaceBuilder::cuboid(const Eigen::Vector3d& center, const Eigen::Matrix3d& axes,
                         const Eigen::Vector3d& half, const Rgb& albedo) {
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d n = axes.col(k);
    const Eigen::Vector3d s = axes.col((k + 1) % 3) * half[(k + 1) % 3];
    const Eigen::Vector3d t = axes.col((k + 2) % 3) * half[(k + 2) % 3];
    for (const double sign : {1.0, -1.0}) {
      const Eigen::Vector3d c = center + sign * half[k] * n;
      quad(c - s - t, c + s - t, c + s + t, c - s + t, sign * n, albedo, Layer::object);
    }
  }
}

int add_box_interior(FaceBuilder& builder, const TrainerBox& box) {
  const Eigen::Vector3d& size = box.size;
  const Eigen::Vector3d low(box.base_p_top_center.x() - 0.5 * size.x(),
                            box.base_p_top_center.y() - 0.5 * size.y(), box.floor_z());
  const Eigen::Vector3d dx(size.x(), 0.0, 0.0);
  const Eigen::Vector3d dy(0.0, size.y(), 0.0);
  const Eigen::Vector3d dz(0.0, 0.0, size.z());
  const int floor = builder.size();  // patterned's first face: the whole floor
  patterned(builder, low, dx, dy, Eigen::Vector3d::UnitZ(), kFloorDark, kFloorLight, true);
  // Walls with horizontal bands (a depth cue), normals pointing inwards.
  patterned(builder, low, dy, dz, Eigen::Vector3d::UnitX(), kWall, kWallBand, false);
  patterned(builder, low + dx, dy, dz, -Eigen::Vector3d::UnitX(), kWall, kWallBand, false);
  patterned(builder, low, dx, dz, Eigen::Vector3d::UnitY(), kWall, kWallBand, false);
  patterned(builder, low + dy, dx, dz, -Eigen::Vector3d::UnitY(), kWall, kWallBand, false);
  return floor;
}

Eigen::Isometry3d ring_pose(const SceneSnapshot& scene, std::size_t i) {
  if (scene.has_task && i < scene.ring_count) return scene.rings[i].base_T_ring;
  const Ring& ring = scene.box->rings[i];
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ring.base_axis)
                      .toRotationMatrix();
  pose.translation() = ring.base_p_center;
  return pose;
}

StrawPose straw_pose(const SceneSnapshot& scene, std::size_t i) {
  if (scene.has_task && i < scene.straw_count) {
    return {scene.straws[i].base_p_center, scene.straws[i].base_axis};
  }
  return {scene.box->straws[i].base_p_center, scene.box->straws[i].base_axis};
}

void add_pegs_and_rings(FaceBuilder& builder, const SceneSnapshot& scene) {
  const TrainerBox& box = *scene.box;
  for (const Peg& peg : box.pegs) {
    builder.cylinder(peg.base_p_foot, peg.base_p_foot + peg.height * Eigen::Vector3d::UnitZ(),
                     0.5 * peg.diameter, kPegSides, kPeg, false, true);
  }
  for (std::size_t i = 0; i < box.straws.size(); ++i) {
    const StrawPose pose = straw_pose(scene, i);
    const Eigen::Vector3d half = 0.5 * box.straws[i].length * pose.axis;
    builder.cylinder(pose.center - half, pose.center + half, 0.5 * box.straws[i].diameter, kStrawSides,
                     kStraw, true, true);
  }
  for (std::size_t i = 0; i < box.rings.size(); ++i) {
    const Ring& ring = box.rings[i];
    const Eigen::Isometry3d pose = ring_pose(scene, i);
    builder.annulus(pose.translation(), pose.linear().col(2), 0.5 * ring.inner_diameter,
                    0.5 * ring.outer_diameter, ring.thickness, kRingSegments,
                    kRingColours[i % kRingColours.size()]);
  }
}

void add_instrument(FaceBuilder& builder, const ArmScene& arm, const InstrumentLook& look) {
  const Eigen::Vector3d h2 = arm.base_T_shaft.translation();
  const Eigen::Vector3d tip = arm.base_T_tt.translation();
  const double length = (tip - h2).norm();
  if (!(length > 1e-6) || !std::isfinite(length)) return;
  const double radius = 0.5 * look.shaft_diameter;
  const int segments =
      std::clamp(static_cast<int>(std::ceil(length / kShaftSegment)), 1, kMaxShaftSegments);
  for (int i = 0; i < segments; ++i) {
    const Eigen::Vector3d a = h2 + (tip - h2) * (double(i) / segments);
    const Eigen::Vector3d b = h2 + (tip - h2) * (double(i + 1) / segments);
    builder.cylinder(a, b, radius, kShaftSides, kShaft, i == 0, i == segments - 1);
  }
  const JawAxes jaws = jaw_axes(arm, look);
  builder.cylinder(tip, jaws.pivot, 0.9 * radius, kShaftSides, kWrist, false, true);
  const Eigen::Vector3d& normal = arm.base_T_tt.linear().col(1);  // of the opening plane
  for (std::size_t k = 0; k < 2; ++k) {
    Eigen::Matrix3d axes;
    axes.col(0) = jaws.along[k];
    axes.col(1) = jaws.across[k];
    axes.col(2) = normal;
    const Eigen::Vector3d center =
        jaws.pivot + 0.5 * look.jaw_length * jaws.along[k] + 0.5 * look.jaw_thickness * jaws.across[k];
    builder.cuboid(center, axes,
                   Eigen::Vector3d(0.5 * look.jaw_length, 0.5 * look.jaw_thickness,
                                   0.5 * look.jaw_width),
                   kJaw);
  }
}

JawAxes jaw_axes(const ArmScene& arm, const InstrumentLook& look) {
  // The jaws open in the tip's x-z plane, symmetrically about its x axis.
  const Eigen::Matrix3d& tt = arm.base_T_tt.linear();
  const double half_angle = 0.5 * std::max(arm.jaw, 0.0);
  JawAxes out;
  out.pivot = arm.base_T_tt.translation() + look.wrist_length * tt.col(0);
  for (std::size_t k = 0; k < 2; ++k) {
    const double side = k == 0 ? 1.0 : -1.0;
    out.along[k] = std::cos(half_angle) * tt.col(0) + side * std::sin(half_angle) * tt.col(2);
    out.across[k] = side * out.along[k].cross(tt.col(1));  // towards side·z, in the opening plane
  }
  return out;
}

std::size_t max_face_count(const TrainerBox& box) {
  const auto tiles = [](double a, double b) {
    return static_cast<std::size_t>(tiles_along(a) * tiles_along(b));
  };
  const Eigen::Vector3d& s = box.size;
  const std::size_t interior =
      5 + tiles(s.x(), s.y()) + 2 * tiles(s.y(), s.z()) + 2 * tiles(s.x(), s.z());
  const std::size_t pegs = box.pegs.size() * (kPegSides + 1);
  const std::size_t rings = box.rings.size() * 4 * kRingSegments;
  const std::size_t straws = box.straws.size() * (kStrawSides + 2);
  const std::size_t instrument = kMaxShaftSegments * kShaftSides + 2 + (kShaftSides + 1) + 2 * 6;
  return interior + pegs + rings + straws + 2 * instrument + max_shadow_count(box);
}

}  // namespace lapsurgie::sim::render
