#pragma once
// The demo calibrates its RCMs itself at start, as a technician would with
// the RCM wizard: it listens to the simulator's calibration camera, runs
// the same RcmSession on the left eye until it solves, and writes rcm.json
// into the demo's calibration directory (the watcher then applies it). The
// arms stay disabled, saying why, until then.

#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/calibration/calibration_config.hpp"
#include "lapsurgie/calibration/sessions.hpp"
#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/video/stereo_source.hpp"

namespace lapsurgie::app {

/// The demo's calibration camera: a free UDP port of this machine and the
/// simulator arguments that draw the calibration targets and stream the
/// camera to it.
struct DemoCalibrationCamera {
  int port = 0;
  std::vector<std::string> simulator_arguments;
};
Expected<DemoCalibrationCamera> plan_demo_calibration_camera();

/// The calibration camera's stream as a source configuration (RTP/H.264,
/// side by side, on `port`).
video::VideoSourceConfig calibration_camera_source(const calibration::CalibrationConfig& config, int port);

class DemoRcmCalibration {
 public:
  static constexpr double kTimeoutS = 45.0;

  static Expected<std::unique_ptr<DemoRcmCalibration>> start(const calibration::CalibrationConfig& config,
                                                             int port, std::filesystem::path directory);
  ~DemoRcmCalibration();
  DemoRcmCalibration(const DemoRcmCalibration&) = delete;
  DemoRcmCalibration& operator=(const DemoRcmCalibration&) = delete;

  /// Owner's thread: nothing while it runs; then the line for people
  /// ("RCM calibrated from 12 frames: …, written to …") or why it failed.
  /// Stops the source once finished. Reports once.
  std::optional<Expected<std::string>> poll();

 private:
  DemoRcmCalibration(const calibration::CalibrationConfig& config, std::filesystem::path directory);
  void on_frame(const devices::video::StereoFrame& frame);  ///< streaming thread
  void finish(Expected<std::string> result);

  calibration::RcmSession session_;  ///< streaming thread only, until finished
  std::filesystem::path directory_;
  std::unique_ptr<devices::video::StereoSource> source_;
  std::int64_t started_ns_ = 0;
  std::int64_t last_frame_ns_ = 0;
  int frames_seen_ = 0;
  std::atomic<bool> finished_{false};
  std::mutex result_mutex_;
  std::optional<Expected<std::string>> result_;
  bool reported_ = false;
};

}  // namespace lapsurgie::app
