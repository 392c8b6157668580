// Images of the targets with known truth (synthetic.hpp). Each output pixel
// is the mean of 2×2 rays; a ray is the pixel undistorted through the lens
// model, met with the board plane, and shaded by what is printed there.
#include "lapsurgie/calibration/synthetic.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <memory>
#include <mutex>

#include "calibration/opencv_bridge.hpp"

namespace lapsurgie::calibration {

namespace {

constexpr float kInk = 20.0F;
constexpr float kPaper = 235.0F;
constexpr float kLid = 200.0F;
constexpr float kBackground = 128.0F;
constexpr int kSamples = 2;  // per pixel and axis

// Normalised ray directions (x/z, y/z) of every sub-sample, row-major.
struct RayMap {
  CameraIntrinsics camera;
  std::vector<cv::Point2f> rays;
};

bool same_camera(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.distortion == b.distortion;
}

// Sub-sample position (OpenCV: integer pixel coordinates are centres).
float sub_sample_at(int index) { return (static_cast<float>(index) + 0.5F) / kSamples - 0.5F; }

// Undistorting every sub-sample is slow (iterative); the lens map is smooth,
// so it is undistorted on a grid every kGrid sub-samples and interpolated
// bilinearly (error ≪ 0.01 px for the test lenses). A test renders many
// views with one camera, so the last map is kept.
std::shared_ptr<const RayMap> rays_of(const CameraIntrinsics& camera) {
  constexpr int kGrid = 8;
  static std::mutex guard;
  static std::shared_ptr<const RayMap> last;
  const std::lock_guard lock(guard);
  if (last && same_camera(last->camera, camera)) return last;
  const int sub_width = camera.width * kSamples;
  const int sub_height = camera.height * kSamples;
  const int columns = (sub_width - 1) / kGrid + 2;  // nodes reach past the last sub-sample
  const int rows = (sub_height - 1) / kGrid + 2;
  std::vector<cv::Point2f> nodes;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) nodes.emplace_back(sub_sample_at(c * kGrid), sub_sample_at(r * kGrid));
  }
  std::vector<cv::Point2f> node_rays;
  cv::undistortPoints(nodes, node_rays, detail::camera_matrix_of(camera),
                      detail::distortion_of(camera), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-9));
  auto map = std::make_shared<RayMap>();
  map->camera = camera;
  map->rays.resize(static_cast<std::size_t>(sub_width) * sub_height);
  for (int row = 0; row < sub_height; ++row) {
    const int r = row / kGrid;
    const float fy = static_cast<float>(row - r * kGrid) / kGrid;
    for (int col = 0; col < sub_width; ++col) {
      const int c = col / kGrid;
      const float fx = static_cast<float>(col - c * kGrid) / kGrid;
      const auto node = [&](int dr, int dc) {
        return node_rays[static_cast<std::size_t>(r + dr) * columns + (c + dc)];
      };
      map->rays[static_cast<std::size_t>(row) * sub_width + col] =
          (node(0, 0) * (1.0F - fx) + node(0, 1) * fx) * (1.0F - fy) +
          (node(1, 0) * (1.0F - fx) + node(1, 1) * fx) * fy;
    }
  }
  last = map;
  return last;
}

// A printed marker: its bits (one byte per cell, black border included) and
// where its first corner and edges lie on the board.
struct MarkerPatch {
  cv::Mat bits;
  Eigen::Vector2d origin;
  Eigen::Vector2d along_x;  // corner 0 → 1, unit
  Eigen::Vector2d along_y;  // corner 0 → 3, unit
  double size = 0.0;
  double quiet_zone = 0.0;  // white label around the marker

  // The ink at p: 0 black, 1 white; negative when p is off the label.
  [[nodiscard]] float shade(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = p - origin;
    const double u = d.dot(along_x) / size;
    const double v = d.dot(along_y) / size;
    const double margin = quiet_zone / size;
    if (u < -margin || v < -margin || u >= 1.0 + margin || v >= 1.0 + margin) return -1.0F;
    if (u < 0.0 || v < 0.0 || u >= 1.0 || v >= 1.0) return 1.0F;
    const int col = static_cast<int>(u * bits.cols);
    const int row = static_cast<int>(v * bits.rows);
    return bits.at<std::uint8_t>(row, col) > 127 ? 1.0F : 0.0F;
  }
};

MarkerPatch patch_of(const cv::Ptr<cv::aruco::Dictionary>& dictionary, int id,
                     const std::array<Eigen::Vector3d, 4>& corners, double quiet_zone) {
  MarkerPatch patch;
  const int cells = dictionary->markerSize + 2;
  cv::aruco::drawMarker(dictionary, id, cells, patch.bits, 1);
  patch.origin = corners[0].head<2>();
  patch.size = (corners[1] - corners[0]).norm();
  patch.along_x = (corners[1] - corners[0]).head<2>().normalized();
  patch.along_y = (corners[3] - corners[0]).head<2>().normalized();
  patch.quiet_zone = quiet_zone;
  return patch;
}

GrayImage blank(const CameraIntrinsics& camera) {
  GrayImage image;
  image.width = std::max(camera.width, 0);
  image.height = std::max(camera.height, 0);
  image.pixels.assign(static_cast<std::size_t>(image.width) * image.height,
                      static_cast<std::uint8_t>(kBackground));
  return image;
}

// Renders the plane z = 0 of the board frame with `shade(board_p) → grey`.
template <typename Shade>
GrayImage render(const CameraIntrinsics& camera, const Eigen::Isometry3d& cam_T_board,
                 const ImageEffects& effects, Shade shade) {
  if (!find_intrinsics_violation(camera).empty() || !detail::is_finite(cam_T_board)) {
    return blank(camera);
  }
  const auto map = rays_of(camera);
  const Eigen::Matrix3d board_R_cam = cam_T_board.linear().transpose();
  const Eigen::Vector3d normal = cam_T_board.linear().col(2);
  const Eigen::Vector3d origin = cam_T_board.translation();
  const double plane_offset = normal.dot(origin);
  const int sub_width = camera.width * kSamples;
  cv::Mat sum(camera.height, camera.width, CV_32F, cv::Scalar(0.0F));
  for (int row = 0; row < camera.height * kSamples; ++row) {
    auto* out = sum.ptr<float>(row / kSamples);
    const cv::Point2f* ray = map->rays.data() + static_cast<std::size_t>(row) * sub_width;
    for (int col = 0; col < sub_width; ++col) {
      const Eigen::Vector3d direction{ray[col].x, ray[col].y, 1.0};
      const double facing = normal.dot(direction);
      float grey = kBackground;
      if (std::abs(facing) > 1e-12) {
        const double distance = plane_offset / facing;
        if (distance > 0.0) {
          const Eigen::Vector3d board_p = board_R_cam * (distance * direction - origin);
          grey = shade(Eigen::Vector2d{board_p.x(), board_p.y()});
        }
      }
      out[col / kSamples] += grey;
    }
  }
  cv::Mat image = sum / static_cast<float>(kSamples * kSamples);
  if (effects.blur_sigma_px > 0.0) {
    cv::GaussianBlur(image, image, cv::Size(0, 0), effects.blur_sigma_px);
  }
  if (effects.occluder) {
    const cv::Rect rect = cv::Rect(effects.occluder->x, effects.occluder->y, effects.occluder->width,
                                   effects.occluder->height) &
                          cv::Rect(0, 0, image.cols, image.rows);
    image(rect).setTo(cv::Scalar(kBackground));
  }
  if (effects.noise_sigma > 0.0) {
    cv::Mat noise(image.size(), CV_32F);
    cv::RNG random(effects.seed);
    random.fill(noise, cv::RNG::NORMAL, 0.0, effects.noise_sigma);
    image += noise;
  }
  GrayImage result = blank(camera);
  cv::Mat bytes(result.height, result.width, CV_8UC1, result.pixels.data());
  image.convertTo(bytes, CV_8U);  // rounds and saturates
  return result;
}

float mix(float black_to_white) { return kInk + black_to_white * (kPaper - kInk); }

}  // namespace

GrayImage render_charuco_view(const CharucoBoardSpec& board, const CameraIntrinsics& camera,
                              const Eigen::Isometry3d& cam_T_board, const ImageEffects& effects) {
  const auto charuco = detail::charuco_board_of(board);
  if (charuco.empty() || board.squares_x < 2 || board.squares_y < 2) return blank(camera);
  // Which marker sits in each square (−1: a black square).
  std::vector<int> marker_in(static_cast<std::size_t>(board.squares_x) * board.squares_y, -1);
  std::vector<MarkerPatch> patches;
  for (std::size_t k = 0; k < charuco->ids.size(); ++k) {
    std::array<Eigen::Vector3d, 4> corners{};
    for (std::size_t c = 0; c < 4; ++c) {
      const auto& p = charuco->objPoints[k][c];
      corners[c] = {p.x, p.y, p.z};
    }
    const Eigen::Vector3d centre = (corners[0] + corners[2]) / 2.0;
    const int i = static_cast<int>(std::floor(centre.x() / board.square_length));
    const int j = static_cast<int>(std::floor(centre.y() / board.square_length));
    marker_in[static_cast<std::size_t>(j) * board.squares_x + i] = static_cast<int>(patches.size());
    patches.push_back(patch_of(charuco->dictionary, charuco->ids[k], corners, 0.0));
  }
  const double s = board.square_length;
  const double margin = s / 2.0;  // white paper around the chessboard
  const double width = board.squares_x * s;
  const double height = board.squares_y * s;
  return render(camera, cam_T_board, effects, [&](const Eigen::Vector2d& p) {
    if (p.x() < -margin || p.y() < -margin || p.x() > width + margin || p.y() > height + margin) {
      return kBackground;
    }
    if (p.x() < 0.0 || p.y() < 0.0 || p.x() >= width || p.y() >= height) return kPaper;
    const int i = static_cast<int>(p.x() / s);
    const int j = static_cast<int>(p.y() / s);
    const int marker = marker_in[static_cast<std::size_t>(j) * board.squares_x + i];
    if (marker < 0) return kInk;
    const float ink = patches[static_cast<std::size_t>(marker)].shade(p);
    return ink < 0.0F ? kPaper : mix(ink);
  });
}

GrayImage render_trainer_board_view(const TrainerBoardSpec& board, const CameraIntrinsics& camera,
                                    const Eigen::Isometry3d& cam_T_board,
                                    const ImageEffects& effects) {
  const auto dictionary = detail::dictionary_named(board.dictionary);
  if (dictionary.empty() || board.markers.empty()) return blank(camera);
  std::vector<MarkerPatch> patches;
  Eigen::Vector2d low = board.port(teleop::Arm::left).head<2>();
  Eigen::Vector2d high = low;
  for (const auto& marker : board.markers) {
    if (marker.id < 0 || marker.id >= dictionary->bytesList.rows) continue;
    patches.push_back(patch_of(dictionary, marker.id, marker.corners(), marker.size / 4.0));
    for (const auto& corner : marker.corners()) {
      low = low.cwiseMin(corner.head<2>());
      high = high.cwiseMax(corner.head<2>());
    }
  }
  for (const auto& port : board.board_p_port) {
    low = low.cwiseMin(port.head<2>());
    high = high.cwiseMax(port.head<2>());
  }
  constexpr double kLidMargin = 0.04;    // m of lid beyond the outermost marker
  constexpr double kPortRadius = 0.006;  // m
  low.array() -= kLidMargin;
  high.array() += kLidMargin;
  return render(camera, cam_T_board, effects, [&](const Eigen::Vector2d& p) {
    if ((p.array() < low.array()).any() || (p.array() > high.array()).any()) return kBackground;
    for (const auto& patch : patches) {
      const float ink = patch.shade(p);
      if (ink >= 0.0F) return mix(ink);
    }
    for (const auto& port : board.board_p_port) {
      if ((p - port.head<2>()).norm() < kPortRadius) return kInk * 2.0F;
    }
    return kLid;
  });
}

}  // namespace lapsurgie::calibration
