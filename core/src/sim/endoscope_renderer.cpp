#include "lapsurgie/sim/endoscope_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "endoscope_renderer_geometry.hpp"

namespace lapsurgie::sim {
namespace {

using render::Face;
using render::Layer;
using render::Rgb;

constexpr int kSubpixelBits = 4;  // fillConvexPoly's `shift`: 1/16 px vertices
constexpr int kMaxClipped = render::kMaxFaceVertices + 6;
// Headlight: brightest at this distance, darker further away (m).
constexpr double kLightReference = 0.12;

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
  cv::Scalar colour;
  int first = 0;  // into the eye's point buffer
  int count = 0;
};

// The clip volume of an eye: the near plane and a guard band of half an
// image around the view, so projected coordinates stay small.
struct ClipPlanes {
  std::array<Eigen::Vector4d, 5> planes;  // a·x + b·y + c·z + d ≥ 0 is inside
};

ClipPlanes clip_planes(const StereoCamera& c) {
  const double x_min = (-0.5 * c.eye_width - c.cx) / c.fx;
  const double x_max = (1.5 * c.eye_width - c.cx) / c.fx;
  const double y_min = (-0.5 * c.eye_height - c.cy) / c.fy;
  const double y_max = (1.5 * c.eye_height - c.cy) / c.fy;
  return {{Eigen::Vector4d(0, 0, 1, -EndoscopeRenderer::kNearPlane),
           Eigen::Vector4d(1, 0, -x_min, 0), Eigen::Vector4d(-1, 0, x_max, 0),
           Eigen::Vector4d(0, 1, -y_min, 0), Eigen::Vector4d(0, -1, y_max, 0)}};
}

// Sutherland–Hodgman against each plane; returns the vertex count.
int clip(std::array<Eigen::Vector3d, kMaxClipped>& poly, int count, const ClipPlanes& clip) {
  std::array<Eigen::Vector3d, kMaxClipped> out;
  for (const Eigen::Vector4d& plane : clip.planes) {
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

}  // namespace

struct EndoscopeRenderer::Impl {
  StereoCamera camera;
  InstrumentLook look;
  ClipPlanes planes;
  std::vector<Face> faces;
  std::array<std::vector<cv::Point>, 2> points;
  std::array<std::vector<Drawn>, 2> drawn;
  cv::Mat yuv444;       // 2·eye_width × eye_height, CV_8UC3 (Y, U, V)
  cv::Mat yuv444_half;  // for the chroma planes
  std::size_t reserved_for = 0;
  std::uint64_t polygons = 0;

  void reserve(const TrainerBox& box) {
    const std::size_t faces_needed = render::max_face_count(box);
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
    const Eigen::Isometry3d cam_T_base = scene.box->base_T_cam.inverse();
    render::FaceBuilder builder(faces, cam_T_base);
    render::add_box_interior(builder, *scene.box);
    render::add_pegs_and_rings(builder, *scene.box);
    for (const ArmScene& arm : scene.arms) render::add_instrument(builder, arm, look);
  }

  void draw_eye(Eye eye, cv::Mat& target) {
    const auto e = static_cast<std::size_t>(eye == Eye::left ? 0 : 1);
    std::vector<cv::Point>& pts = points[e];
    std::vector<Drawn>& list = drawn[e];
    pts.clear();
    list.clear();
    const Eigen::Vector3d origin = camera.cam_T_eye(eye).translation();
    std::array<Eigen::Vector3d, kMaxClipped> poly;
    for (const Face& face : faces) {
      if (face.cull_back && face.cam_normal.dot(face.cam_p[0] - origin) >= 0.0) continue;
      for (int i = 0; i < face.count; ++i) {
        const auto k = static_cast<std::size_t>(i);
        poly[k] = camera.eye_point(eye, face.cam_p[k]);
      }
      const int n = clip(poly, face.count, planes);
      if (n == 0) continue;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      Drawn d;
      d.first = static_cast<int>(pts.size());
      d.count = n;
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d& p = poly[static_cast<std::size_t>(i)];
        centroid += p;
        // OpenCV's fill puts pixel centres at +0.5; the camera model at integers.
        const Eigen::Vector2d px =
            (camera.project(p) + Eigen::Vector2d::Constant(0.5)) * double(1 << kSubpixelBits);
        pts.emplace_back(static_cast<int>(std::lround(px.x())),
                         static_cast<int>(std::lround(px.y())));
      }
      centroid /= n;
      d.distance = centroid.norm();
      d.layer = face.layer;
      // Headlight at the lens: Lambert on the face, dimmer with distance.
      const double facing = std::abs(face.cam_normal.dot(centroid) / d.distance);
      const double light = (0.5 + 0.5 * facing) *
                           std::clamp(kLightReference / d.distance, 0.45, 1.35);
      d.colour = yuv709(Rgb{face.albedo.r * light, face.albedo.g * light, face.albedo.b * light});
      list.push_back(d);
    }
    std::sort(list.begin(), list.end(), [](const Drawn& a, const Drawn& b) {
      if (a.layer != b.layer) return a.layer < b.layer;
      return a.distance > b.distance;
    });
    for (const Drawn& d : list) {
      // The box's surfaces abut each other: antialiasing there costs time, shows nothing.
      const int line = d.layer == Layer::object ? cv::LINE_AA : cv::LINE_8;
      cv::fillConvexPoly(target, &pts[static_cast<std::size_t>(d.first)], d.count, d.colour, line,
                         kSubpixelBits);
    }
    polygons += list.size();
  }
};

EndoscopeRenderer::EndoscopeRenderer(const StereoCamera& camera, const InstrumentLook& look)
    : impl_(std::make_unique<Impl>()) {
  impl_->camera = camera;
  impl_->look = look;
  impl_->planes = clip_planes(camera);
  impl_->yuv444.create(camera.eye_height, 2 * camera.eye_width, CV_8UC3);
  impl_->yuv444_half.create(camera.eye_height / 2, camera.eye_width, CV_8UC3);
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
  r.yuv444.setTo(yuv709(Rgb{}));  // outside the box: black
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
