#include "lapsurgie/sim/endoscope_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "calibration_target_faces.hpp"
#include "endoscope_renderer_geometry.hpp"
#include "lapsurgie/sim/calibration_targets.hpp"

namespace lapsurgie::sim {
namespace {

using render::Face;
using render::Layer;
using render::Rgb;

constexpr int kSubpixelBits = 4;  // fillConvexPoly's `shift`: 1/16 px vertices
constexpr int kMaxClipped = render::kMaxFaceVertices + 7;
// Headlight: brightest at this distance, darker further away (m).
constexpr double kLightReference = 0.16;
// Inside the box: this much of a surface's light reaches it whatever its
// slant (light scattered by the box), the rest is Lambert's cosine.
constexpr double kAmbient = 0.25;
// Outside the box: a grey table around it, room light from above.
constexpr Rgb kTable{72.0, 72.0, 78.0};

// BT.709 limited range (the I420 contract), so colours survive any decoder.
cv::Scalar yuv709(const Rgb& c) {
  const double r = std::clamp(c.r, 0.0, 255.0) / 255.0;
  const double g = std::clamp(c.g, 0.0, 255.0) / 255.0;
  const double b = std::clamp(c.b, 0.0, 255.0) / 255.0;
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  return {16.0 + 219.0 * y, 128.0 + 224.0 * (b - y) / 1.8556, 128.0 + 224.0 * (r - y) / 1.5748};
}

// One polygon of one eye, ready to fill.
struct Drawn {
  double distance = 0.0;
  Layer layer = Layer::object;
  std::uint8_t decal = 0;
  bool smooth = false;
  cv::Scalar colour;
  int first = 0;  // into the eye's point buffer
  int count = 0;
};

// The clip volume of an eye: the near plane and a guard band of half an
// image around the view, so projected coordinates stay small; outside the
// box, objects also end at the lid (below it they are hidden).
struct ClipPlanes {
  std::array<Eigen::Vector4d, 6> planes;  // a·x + b·y + c·z + d ≥ 0 is inside
  int count = 5;
};

ClipPlanes clip_planes(const StereoCamera& c) {
  const double x_min = (-0.5 * c.eye_width - c.cx) / c.fx;
  const double x_max = (1.5 * c.eye_width - c.cx) / c.fx;
  const double y_min = (-0.5 * c.eye_height - c.cy) / c.fy;
  const double y_max = (1.5 * c.eye_height - c.cy) / c.fy;
  return {{Eigen::Vector4d(0, 0, 1, -EndoscopeRenderer::kNearPlane),
           Eigen::Vector4d(1, 0, -x_min, 0), Eigen::Vector4d(-1, 0, x_max, 0),
           Eigen::Vector4d(0, 1, -y_min, 0), Eigen::Vector4d(0, -1, y_max, 0),
           Eigen::Vector4d::Zero()},
          5};
}

// Sutherland–Hodgman against each plane; returns the vertex count.
int clip(std::array<Eigen::Vector3d, kMaxClipped>& poly, int count, const ClipPlanes& clip) {
  std::array<Eigen::Vector3d, kMaxClipped> out;
  for (int p = 0; p < clip.count; ++p) {
    const Eigen::Vector4d& plane = clip.planes[static_cast<std::size_t>(p)];
    int n = 0;
    for (int i = 0; i < count && n < kMaxClipped - 1; ++i) {
      const Eigen::Vector3d& a = poly[static_cast<std::size_t>(i)];
      const Eigen::Vector3d& b = poly[static_cast<std::size_t>((i + 1) % count)];
      const double da = plane.head<3>().dot(a) + plane[3];
      const double db = plane.head<3>().dot(b) + plane[3];
      if (da >= 0.0) out[static_cast<std::size_t>(n++)] = a;
      if ((da >= 0.0) != (db >= 0.0)) {
        out[static_cast<std::size_t>(n++)] = a + (b - a) * (da / (da - db));
      }
    }
    std::copy_n(out.begin(), n, poly.begin());
    count = n;
    if (count < 3) return 0;
  }
  return count;
}

// OpenCV's antialiased fill draws a one-pixel antialiased line centred on
// each edge, so a shape comes out half a pixel larger all round (markers'
// corners measured 0.5-0.7 px outwards): move each edge half a pixel in.
// Polygons too small for that are left as they are.
void inset_half_pixel(std::array<Eigen::Vector2d, kMaxClipped>& p, int n) {
  const auto k = [n](int i) { return static_cast<std::size_t>((i + n) % n); };
  double area = 0.0;
  for (int i = 0; i < n; ++i) area += p[k(i)].x() * p[k(i + 1)].y() - p[k(i + 1)].x() * p[k(i)].y();
  if (!(std::abs(area) > 4.0)) return;  // under ~2 px²
  const double side = area > 0.0 ? 1.0 : -1.0;
  std::array<Eigen::Vector2d, kMaxClipped> out;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d a = p[k(i)] - p[k(i - 1)];  // edge into vertex i
    const Eigen::Vector2d b = p[k(i + 1)] - p[k(i)];  // edge out of it
    if (a.norm() < 1e-6 || b.norm() < 1e-6) return;
    const Eigen::Vector2d na = side * Eigen::Vector2d(-a.y(), a.x()).normalized();  // inwards
    const Eigen::Vector2d nb = side * Eigen::Vector2d(-b.y(), b.x()).normalized();
    const Eigen::Vector2d bisector = na + nb;
    const double cosine = 0.5 * bisector.dot(na);  // (1 + na·nb) / 2
    if (!(cosine > 0.05)) return;  // a very sharp vertex: leave the polygon as it is
    out[k(i)] = p[k(i)] + 0.5 * bisector / (2.0 * cosine);
  }
  double inset_area = 0.0;
  for (int i = 0; i < n; ++i) {
    inset_area += out[k(i)].x() * out[k(i + 1)].y() - out[k(i + 1)].x() * out[k(i)].y();
  }
  if (inset_area * side < 0.25 * std::abs(area)) return;
  std::copy_n(out.begin(), n, p.begin());
}

// How bright a face is: its sheet's depth and light for printed faces.
struct Shade {
  double distance = -1.0;  // < 0: not computed yet
  double light = 1.0;
};

}  // namespace

struct EndoscopeRenderer::Impl {
  StereoCamera camera;
  InstrumentLook look;
  RenderContent content;
  ClipPlanes planes;
  render::PrintedSheet lid_print;
  render::PrintedSheet target_print;
  bool exterior = false;
  Eigen::Vector3d cam_up = Eigen::Vector3d::UnitZ();   // room light direction, in cam
  Eigen::Vector4d cam_lid_plane = Eigen::Vector4d::Zero();  // objects above the lid, in cam
  std::vector<Face> faces;
  std::vector<Shade> shades;
  std::array<std::vector<cv::Point>, 2> points;
  std::array<std::vector<Drawn>, 2> drawn;
  cv::Mat yuv444;       // 2·eye_width × eye_height, CV_8UC3 (Y, U, V)
  cv::Mat yuv444_half;  // for the chroma planes
  std::size_t reserved_for = 0;
  std::uint64_t polygons = 0;

  void reserve(const TrainerBox& box) {
    const std::size_t faces_needed = render::max_face_count(box) +
                                     render::print_face_count(lid_print) +
                                     render::print_face_count(target_print) + 2 * 24;
    if (faces_needed <= reserved_for) return;
    faces.reserve(faces_needed);
    for (int e = 0; e < 2; ++e) {
      points[static_cast<std::size_t>(e)].reserve(faces_needed * kMaxClipped);
      drawn[static_cast<std::size_t>(e)].reserve(faces_needed);
    }
    reserved_for = faces_needed;
  }

  void build(const SceneSnapshot& scene) {
    faces.clear();
    const TrainerBox& box = *scene.box;
    const Eigen::Isometry3d cam_T_base =
        (exterior ? box.calibration_camera.base_T_cam : box.base_T_cam).inverse();
    render::FaceBuilder builder(faces, cam_T_base);
    if (exterior) {
      render::add_box_exterior(builder, box, lid_print);
      for (const ArmScene& arm : scene.arms) render::add_hand(builder, arm);
      cam_up = cam_T_base.linear() * Eigen::Vector3d::UnitZ();
      cam_lid_plane.head<3>() = cam_up;
      cam_lid_plane[3] = -cam_up.dot(cam_T_base * box.base_p_top_center);
    } else {
      const int floor = render::add_box_interior(builder, box);
      render::add_shadows(builder, floor, scene, look);
      render::add_pegs_and_rings(builder, scene);
    }
    for (const ArmScene& arm : scene.arms) render::add_instrument(builder, arm, look);
    if (content.tip_target) {
      render::add_tip_target(builder,
                             base_T_tip_target(box, scene.arm(teleop::Arm::right).base_T_tt),
                             simulated_tip_target(), target_print);
    }
  }

  // Inside the box the endoscope's own light, at the eye: Lambert's cosine
  // between the face's normal and the ray to the lens, over an ambient
  // floor, dimming with distance. Outside, room light from above.
  [[nodiscard]] double light_of(const Eigen::Vector3d& cam_normal, const Eigen::Vector3d& centroid,
                                double distance) const {
    if (exterior) return 0.45 + 0.55 * std::abs(cam_normal.dot(cam_up));
    const double facing = std::abs(cam_normal.dot(centroid) / distance);
    return (kAmbient + (1.0 - kAmbient) * facing) * std::clamp(kLightReference / distance, 0.5, 1.25);
  }

  Shade shade_of(Eye eye, const Face& face) const {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int i = 0; i < face.count; ++i) {
      centroid += camera.eye_point(eye, face.cam_p[static_cast<std::size_t>(i)]);
    }
    centroid /= face.count;
    const double distance = centroid.norm();
    return {distance, light_of(face.cam_normal, centroid, distance)};
  }

  void draw_eye(Eye eye, cv::Mat& target) {
    const auto e = static_cast<std::size_t>(eye == Eye::left ? 0 : 1);
    std::vector<cv::Point>& pts = points[e];
    std::vector<Drawn>& list = drawn[e];
    pts.clear();
    list.clear();
    const Eigen::Vector3d origin = camera.cam_T_eye(eye).translation();
    ClipPlanes object_planes = planes;
    if (exterior) {  // the lid plane in this eye's frame (cam shifted by the eye's origin)
      Eigen::Vector4d plane = cam_lid_plane;
      plane[3] += cam_lid_plane.head<3>().dot(origin);
      object_planes.planes[5] = plane;
      object_planes.count = 6;
    }
    shades.assign(faces.size(), Shade{});
    std::array<Eigen::Vector3d, kMaxClipped> poly;
    for (const Face& face : faces) {
      if (face.cull_back && face.cam_normal.dot(face.cam_p[0] - origin) >= 0.0) continue;
      for (int i = 0; i < face.count; ++i) {
        const auto k = static_cast<std::size_t>(i);
        poly[k] = camera.eye_point(eye, face.cam_p[k]);
      }
      const bool printed = face.anchor != render::kNoAnchor;
      const int n =
          clip(poly, face.count, face.layer == Layer::object && !printed ? object_planes : planes);
      if (n == 0) continue;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      Drawn d;
      d.first = static_cast<int>(pts.size());
      d.count = n;
      d.smooth = face.layer == Layer::object || printed;
      std::array<Eigen::Vector2d, kMaxClipped> px;
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d& p = poly[static_cast<std::size_t>(i)];
        centroid += p;
        // OpenCV's fill and corner finders put pixel centres at integers, as
        // the camera model does (measured: the calibration test's markers).
        px[static_cast<std::size_t>(i)] = camera.project(p);
      }
      if (d.smooth) inset_half_pixel(px, n);
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector2d q = px[static_cast<std::size_t>(i)] * double(1 << kSubpixelBits);
        pts.emplace_back(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())));
      }
      centroid /= n;
      Shade shade;
      if (printed) {  // the whole sheet's depth and light: its print sorts and shades with it
        Shade& sheet = shades[static_cast<std::size_t>(face.anchor)];
        if (sheet.distance < 0.0) sheet = shade_of(eye, faces[static_cast<std::size_t>(face.anchor)]);
        shade = sheet;
      } else {
        shade.distance = centroid.norm();
        shade.light = light_of(face.cam_normal, centroid, shade.distance);
      }
      d.distance = shade.distance;
      d.layer = face.layer;
      d.decal = face.decal;
      const double light = shade.light;
      d.colour = yuv709(Rgb{face.albedo.r * light, face.albedo.g * light, face.albedo.b * light});
      list.push_back(d);
    }
    std::sort(list.begin(), list.end(), [](const Drawn& a, const Drawn& b) {
      if (a.layer != b.layer) return a.layer < b.layer;
      if (a.distance != b.distance) return a.distance > b.distance;
      return a.decal < b.decal;
    });
    for (const Drawn& d : list) {
      // The box's surfaces abut each other: antialiasing there costs time, shows
      // nothing. Objects and printed markers need it (sub-pixel corners).
      const int line = d.smooth ? cv::LINE_AA : cv::LINE_8;
      cv::fillConvexPoly(target, &pts[static_cast<std::size_t>(d.first)], d.count, d.colour, line,
                         kSubpixelBits);
    }
    polygons += list.size();
  }
};

EndoscopeRenderer::EndoscopeRenderer(const StereoCamera& camera, const InstrumentLook& look,
                                     const RenderContent& content)
    : impl_(std::make_unique<Impl>()) {
  impl_->camera = camera;
  impl_->look = look;
  impl_->content = content;
  impl_->exterior = content.viewpoint == Viewpoint::calibration_camera;
  if (impl_->exterior) impl_->lid_print = render::print_trainer_board(simulated_trainer_board());
  if (content.tip_target) impl_->target_print = render::print_charuco_board(simulated_tip_target());
  impl_->planes = clip_planes(camera);
  impl_->yuv444.create(camera.eye_height, 2 * camera.eye_width, CV_8UC3);
  impl_->yuv444_half.create(camera.eye_height / 2, camera.eye_width, CV_8UC3);
}

Eigen::Vector3d EndoscopeRenderer::base_shadow_direction() {
  return Eigen::Vector3d(-0.08, 0.06, -1.0).normalized();
}

EndoscopeRenderer::~EndoscopeRenderer() = default;
EndoscopeRenderer::EndoscopeRenderer(EndoscopeRenderer&&) noexcept = default;
EndoscopeRenderer& EndoscopeRenderer::operator=(EndoscopeRenderer&&) noexcept = default;

bool EndoscopeRenderer::render(const SceneSnapshot& scene, const video::I420View& image) {
  Impl& r = *impl_;
  if (!scene.box || image.width != image_width() || image.height != image_height() ||
      image.y == nullptr || image.u == nullptr || image.v == nullptr) {
    return false;
  }
  r.reserve(*scene.box);
  r.build(scene);
  r.polygons = 0;
  r.yuv444.setTo(yuv709(r.exterior ? kTable : Rgb{}));  // inside the box, beyond it: black
  const int w = r.camera.eye_width;
  const int h = r.camera.eye_height;
  cv::Mat left = r.yuv444(cv::Rect(0, 0, w, h));
  cv::Mat right = r.yuv444(cv::Rect(w, 0, w, h));
  r.draw_eye(Eye::left, left);
  r.draw_eye(Eye::right, right);

  // Y at full resolution straight into the caller's plane; U, V averaged 2×2.
  const auto plane = [](int rows, int cols, std::uint8_t* data, int stride) {
    return cv::Mat(rows, cols, CV_8UC1, data, static_cast<std::size_t>(stride));
  };
  cv::Mat y_plane = plane(image.height, image.width, image.y, image.y_stride);
  cv::extractChannel(r.yuv444, y_plane, 0);
  cv::resize(r.yuv444, r.yuv444_half, r.yuv444_half.size(), 0.0, 0.0, cv::INTER_AREA);
  std::array<cv::Mat, 2> chroma{
      plane(image.height / 2, image.width / 2, image.u, image.u_stride),
      plane(image.height / 2, image.width / 2, image.v, image.v_stride)};
  constexpr std::array<int, 4> kFromTo{1, 0, 2, 1};
  cv::mixChannels(&r.yuv444_half, 1, chroma.data(), 2, kFromTo.data(), 2);
  return true;
}

const StereoCamera& EndoscopeRenderer::camera() const { return impl_->camera; }
const RenderContent& EndoscopeRenderer::content() const { return impl_->content; }
int EndoscopeRenderer::image_width() const { return 2 * impl_->camera.eye_width; }
int EndoscopeRenderer::image_height() const { return impl_->camera.eye_height; }
std::uint64_t EndoscopeRenderer::last_polygon_count() const { return impl_->polygons; }

I420Image::I420Image(int width, int height)
    : width_(width),
      height_(height),
      pixels_(std::make_unique<std::uint8_t[]>(static_cast<std::size_t>(width) * height * 3 / 2)) {}

namespace {

// Y, then U, then V, each plane's stride its width.
video::I420View contiguous_view(std::uint8_t* pixels, int width, int height) {
  video::I420View v;
  v.width = width;
  v.height = height;
  v.y = pixels;
  v.y_stride = width;
  v.u = v.y + static_cast<std::ptrdiff_t>(width) * height;
  v.u_stride = width / 2;
  v.v = v.u + static_cast<std::ptrdiff_t>(width / 2) * (height / 2);
  v.v_stride = width / 2;
  return v;
}

}  // namespace

video::I420View I420Image::view() { return contiguous_view(pixels_.get(), width_, height_); }

video::ConstI420View I420Image::view() const {
  return contiguous_view(pixels_.get(), width_, height_);
}

}  // namespace lapsurgie::sim
