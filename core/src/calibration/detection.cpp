// Markers and ChArUco corners in one grey image (detection.hpp).
#include "lapsurgie/calibration/detection.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>

#include "calibration/opencv_bridge.hpp"

namespace lapsurgie::calibration {

namespace {

struct RawMarkers {
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
};

bool usable(const GrayImageView& image) {
  return image.pixels != nullptr && image.width > 0 && image.height > 0 &&
         image.stride >= image.width;
}

// Markers of the dictionary, keeping only the ids `wanted` accepts.
template <typename Wanted>
RawMarkers find_markers(const cv::Mat& image, const cv::Ptr<cv::aruco::Dictionary>& dictionary,
                        int refinement, Wanted wanted) {
  auto parameters = cv::aruco::DetectorParameters::create();
  parameters->cornerRefinementMethod = refinement;
  RawMarkers found;
  cv::aruco::detectMarkers(image, dictionary, found.corners, found.ids, parameters);
  RawMarkers kept;
  for (std::size_t i = 0; i < found.ids.size(); ++i) {
    if (wanted(found.ids[i])) {
      kept.ids.push_back(found.ids[i]);
      kept.corners.push_back(found.corners[i]);
    }
  }
  return kept;
}

std::vector<DetectedMarker> to_markers(const RawMarkers& raw) {
  std::vector<DetectedMarker> markers;
  for (std::size_t i = 0; i < raw.ids.size(); ++i) {
    DetectedMarker marker;
    marker.id = raw.ids[i];
    for (std::size_t c = 0; c < 4; ++c) marker.corners_px[c] = {raw.corners[i][c].x, raw.corners[i][c].y};
    markers.push_back(marker);
  }
  return markers;
}

// Of the image smoothed by σ = 1 px first, so that sensor noise does not
// count as detail (without it, noise of σ 2.5 grey levels alone scores 125).
double laplacian_variance(const cv::Mat& image) {
  cv::Mat smoothed;
  cv::GaussianBlur(image, smoothed, cv::Size(0, 0), 1.0);
  cv::Mat laplacian;
  cv::Laplacian(smoothed, laplacian, CV_64F);
  cv::Scalar mean;
  cv::Scalar deviation;
  cv::meanStdDev(laplacian, mean, deviation);
  return deviation[0] * deviation[0];
}

// Over the markers' bounding box: the board, not the background, decides.
double markers_sharpness(const cv::Mat& image, const RawMarkers& raw) {
  if (raw.corners.empty()) return 0.0;
  std::vector<cv::Point2f> all;
  for (const auto& quad : raw.corners) all.insert(all.end(), quad.begin(), quad.end());
  const cv::Rect box = cv::boundingRect(all) & cv::Rect(0, 0, image.cols, image.rows);
  if (box.width < 3 || box.height < 3) return 0.0;
  return laplacian_variance(image(box));
}

// OpenCV 4.6's interpolateCornersCharuco returns the chessboard corners
// half a pixel down-right of where cornerSubPix (pixel centres at integers,
// the convention of projectPoints and calibration) puts them: measured on
// CharucoBoard::draw() images and on rendered views. cornerSubPix again
// from there, with OpenCV's window rule (clear of the nearest marker corner).
void refine_corners(const cv::Mat& image, const RawMarkers& raw, std::vector<cv::Point2f>& corners) {
  constexpr int kLargestHalfWindow = 10;
  constexpr int kSmallestHalfWindow = 2;
  for (auto& corner : corners) {
    double nearest = 1e9;
    for (const auto& quad : raw.corners) {
      for (const auto& marker_corner : quad) nearest = std::min(nearest, cv::norm(marker_corner - corner));
    }
    const int half = std::clamp(static_cast<int>(nearest - 2.0), kSmallestHalfWindow, kLargestHalfWindow);
    std::vector<cv::Point2f> one{corner};
    cv::cornerSubPix(image, one, cv::Size(half, half), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01));
    // A corner that ran off (no chessboard corner there) keeps OpenCV's place.
    if (cv::norm(one[0] - corner) < 2.0) corner = one[0];
  }
}

}  // namespace

Detection detect_trainer_board(const GrayImageView& image, const TrainerBoardSpec& board) {
  Detection detection;
  const auto dictionary = detail::dictionary_named(board.dictionary);
  if (!usable(image) || dictionary.empty()) return detection;
  const cv::Mat pixels = detail::as_mat(image);
  const RawMarkers raw =
      find_markers(pixels, dictionary, cv::aruco::CORNER_REFINE_SUBPIX,
                   [&](int id) { return board.marker(id) != nullptr; });
  detection.markers = to_markers(raw);
  detection.sharpness = markers_sharpness(pixels, raw);
  return detection;
}

Detection detect_charuco(const GrayImageView& image, const CharucoBoardSpec& board,
                         const CameraIntrinsics* intrinsics) {
  Detection detection;
  const auto charuco = detail::charuco_board_of(board);
  if (!usable(image) || charuco.empty()) return detection;
  const cv::Mat pixels = detail::as_mat(image);
  const int first = board.first_marker_id;
  const int last = first + board.marker_count() - 1;
  // No sub-pixel refinement of a ChArUco board's markers: their corners sit
  // a few pixels from the chessboard corners, which pull cornerSubPix off
  // them (4–6 px on the test views); the chessboard corners are refined.
  const RawMarkers raw = find_markers(pixels, charuco->dictionary, cv::aruco::CORNER_REFINE_NONE,
                                      [&](int id) { return id >= first && id <= last; });
  detection.markers = to_markers(raw);
  detection.sharpness = markers_sharpness(pixels, raw);
  if (raw.ids.empty()) return detection;

  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  if (intrinsics != nullptr && find_intrinsics_violation(*intrinsics).empty()) {
    cv::aruco::interpolateCornersCharuco(raw.corners, raw.ids, pixels, charuco, corners, ids,
                                         detail::camera_matrix_of(*intrinsics),
                                         detail::distortion_of(*intrinsics));
  } else {
    cv::aruco::interpolateCornersCharuco(raw.corners, raw.ids, pixels, charuco, corners, ids);
  }
  refine_corners(pixels, raw, corners);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    detection.corners.push_back({ids[i], {corners[i].x, corners[i].y}});
  }
  return detection;
}

double image_sharpness(const GrayImageView& image) {
  if (!usable(image)) return 0.0;
  return laplacian_variance(detail::as_mat(image));
}

}  // namespace lapsurgie::calibration
