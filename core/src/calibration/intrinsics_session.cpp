// Capturing ChArUco views for the intrinsics (sessions.hpp): enough corners,
// sharp, and not the same view again; coverage of the image as progress.
#include <algorithm>
#include <map>

#include "calibration/pose_statistics.hpp"
#include "calibration/session_checks.hpp"
#include "lapsurgie/calibration/sessions.hpp"

namespace lapsurgie::calibration {

namespace {

// Mean pixel motion of the corners two views share; none shared: far apart.
double mean_corner_motion(const Detection& a, const Detection& b) {
  std::map<int, Eigen::Vector2d> first;
  for (const auto& corner : a.corners) first[corner.id] = corner.pixel;
  double sum = 0.0;
  int shared = 0;
  for (const auto& corner : b.corners) {
    const auto match = first.find(corner.id);
    if (match == first.end()) continue;
    sum += (match->second - corner.pixel).norm();
    ++shared;
  }
  return shared == 0 ? 1e9 : sum / shared;
}

std::vector<Eigen::Vector2d> pixels_of(const std::vector<Detection>& views) {
  std::vector<Eigen::Vector2d> pixels;
  for (const auto& view : views) {
    for (const auto& corner : view.corners) pixels.push_back(corner.pixel);
  }
  return pixels;
}

}  // namespace

IntrinsicsSession::IntrinsicsSession(std::string camera, CharucoBoardSpec board, IntrinsicsRules rules)
    : camera_(std::move(camera)), board_(std::move(board)), rules_(rules) {}

FrameCheck IntrinsicsSession::add_frame(const GrayImageView& image, std::string name) {
  if (!kept_.empty() && (image.width != width_ || image.height != height_)) {
    return detail::refuse({FrameVerdict::no_pose, "image " + std::to_string(image.width) + "×" +
                                                      std::to_string(image.height) +
                                                      " px, this session's images are " +
                                                      std::to_string(width_) + "×" +
                                                      std::to_string(height_) + " px"},
                          {}, refused_, last_reason_);
  }
  Detection detection = detect_charuco(image, board_);
  if (auto refusal = detail::check_count(static_cast<int>(detection.corners.size()),
                                         rules_.min_corners, "board corners",
                                         "show more of the board, closer")) {
    return detail::refuse(std::move(*refusal), std::move(detection), refused_, last_reason_);
  }
  if (auto refusal = detail::check_sharpness(detection.sharpness, rules_.min_sharpness)) {
    return detail::refuse(std::move(*refusal), std::move(detection), refused_, last_reason_);
  }
  for (std::size_t i = 0; i < kept_.size(); ++i) {
    if (mean_corner_motion(kept_[i], detection) < rules_.min_view_change_px) {
      return detail::refuse({FrameVerdict::duplicate_view, "view too close to capture " +
                                                               std::to_string(i + 1) +
                                                               ": tilt or move the board"},
                            std::move(detection), refused_, last_reason_);
    }
  }
  width_ = image.width;
  height_ = image.height;
  kept_.push_back(detection);
  names_.push_back(std::move(name));
  FrameCheck check;
  check.verdict = FrameVerdict::kept;
  check.detection = std::move(detection);
  return check;
}

SessionProgress IntrinsicsSession::progress() const {
  SessionProgress progress;
  progress.frames_kept = static_cast<int>(kept_.size());
  progress.frames_refused = refused_;
  progress.frames_needed = rules_.min_frames;
  progress.coverage = detail::image_coverage(pixels_of(kept_), width_, height_);
  progress.last_reason = last_reason_;
  return progress;
}

Expected<IntrinsicsResult> IntrinsicsSession::solve(UnixMillis now) const {
  if (static_cast<int>(kept_.size()) < rules_.min_frames) {
    return Error{std::to_string(kept_.size()) + " views captured, " + std::to_string(rules_.min_frames) +
                 " needed"};
  }
  const double coverage = detail::image_coverage(pixels_of(kept_), width_, height_);
  if (coverage < rules_.min_coverage) {
    return Error{"the views cover " + detail::number(coverage * 100.0, 0) + " % of the image, " +
                 detail::number(rules_.min_coverage * 100.0, 0) +
                 " % needed: show the board near the image's edges and corners"};
  }
  auto solved = solve_intrinsics(kept_, board_, width_, height_);
  if (!solved) return solved.error();
  IntrinsicsResult result = std::move(solved).value();
  if (result.rms_reprojection_px > rules_.max_rms_reprojection_px) {
    return Error{"residual " + detail::number(result.rms_reprojection_px, 2) + " px over the " +
                 detail::number(rules_.max_rms_reprojection_px, 2) +
                 " px limit: refocus, hold the board flat and still, capture again"};
  }
  result.camera = camera_;
  result.inputs = names_;
  result.time = now;
  return result;
}

void IntrinsicsSession::clear() {
  kept_.clear();
  names_.clear();
  refused_ = 0;
  last_reason_.clear();
  width_ = 0;
  height_ = 0;
}

}  // namespace lapsurgie::calibration
