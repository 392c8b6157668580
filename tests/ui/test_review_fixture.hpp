#pragma once
// The review tests' fixture recording, built in memory: 10 s at 100 Hz (the
// left θ1 ramping 0 → 44°, the left arm clutched from 4 to 5 s, the right
// arm in fault from 6 s), two journal events and a task event, and 30 video
// frames every 250 ms from 0.1 s in two files, read by a fake RecordedVideo
// whose pictures encode the frame number in their colour.
#include <QColor>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "lapsurgie/devices/recording/recording_types.hpp"
#include "lapsurgie/devices/video/recorded_video.hpp"
#include "lapsurgie/ui/review/review_window.hpp"

namespace lapsurgie::review_test {

namespace rec = lapsurgie::recording;
namespace dr = lapsurgie::devices::recording;
namespace dv = lapsurgie::devices::video;
using lapsurgie::teleop::Arm;
using lapsurgie::teleop::ArmState;

constexpr std::int64_t kStart = 1'700'000'000'000'000'000;
constexpr std::int64_t kMs = 1'000'000;
constexpr int kEyeWidth = 320, kEyeHeight = 240;
constexpr int kFramesPerFile = 15;
constexpr std::int64_t kPtsStep = 40 * kMs;

inline std::int64_t at(double seconds) { return kStart + static_cast<std::int64_t>(std::llround(seconds * 1e9)); }

/// Frame n's colour: red and green from n, blue fixed.
inline QRgb frame_colour(int n) { return qRgb(8 * n, 255 - 8 * n, 77); }

/// A recorded file of frames whose colour encodes their number.
class FakeVideo : public dv::RecordedVideo {
 public:
  explicit FakeVideo(int file) : file_(file) {}
  lapsurgie::Expected<dv::DecodedImage> frame_at(std::int64_t pts_ns) override {
    const int n = file_ * kFramesPerFile + static_cast<int>(pts_ns / kPtsStep);
    dv::DecodedImage image;
    image.width = 2 * kEyeWidth;
    image.height = kEyeHeight;
    image.stride = image.width * 4 + 16;  // padded rows, as a decoder may give
    image.pts_ns = pts_ns;
    image.bgrx.resize(static_cast<std::size_t>(image.stride) * image.height);
    const QRgb colour = frame_colour(n);
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        std::uint8_t* pixel = image.bgrx.data() + static_cast<std::size_t>(y) * image.stride + 4 * x;
        pixel[0] = static_cast<std::uint8_t>(qBlue(colour));
        pixel[1] = static_cast<std::uint8_t>(qGreen(colour));
        pixel[2] = static_cast<std::uint8_t>(qRed(colour));
        pixel[3] = 0;
      }
    }
    return image;
  }
  [[nodiscard]] std::int64_t duration_ns() const override { return kFramesPerFile * kPtsStep; }

 private:
  int file_;
};

inline lapsurgie::ui::review::VideoOpener fake_opener(std::map<std::string, int>* opens) {
  return [opens](const std::filesystem::path& file) -> lapsurgie::Expected<std::unique_ptr<dv::RecordedVideo>> {
    ++(*opens)[file.filename().string()];
    if (file.filename() == "video_0.mkv") return std::unique_ptr<dv::RecordedVideo>(std::make_unique<FakeVideo>(0));
    if (file.filename() == "video_1.mkv") return std::unique_ptr<dv::RecordedVideo>(std::make_unique<FakeVideo>(1));
    return lapsurgie::Error{file.string() + ": no such file"};
  };
}

inline double left_theta1_deg(double t) { return 4.4 * t; }

inline dr::Recording fixture() {
  dr::Recording recording;
  recording.directory = "/nonexistent/review-fixture";
  recording.info.starting_time_ns = kStart;
  recording.info.duration_ns = 10'000 * kMs;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 0.01;
    dr::RecordedCycle cycle;
    cycle.wall_ns = kStart + k * 10 * kMs;
    cycle.record.t = 100.0 + t;
    cycle.record.cycle = static_cast<std::uint64_t>(k);
    auto& left = cycle.record.arms[0];
    left.state = t < 1.0 ? ArmState::disabled : (t >= 4.0 && t < 5.0 ? ArmState::clutched : ArmState::engaged);
    left.published = left.state == ArmState::engaged;
    left.inverse_ran = left.published;
    left.inverse_status = lapsurgie::kinematics::Status::ok;
    left.theta1 = left_theta1_deg(t) * M_PI / 180.0;
    left.theta2 = -5.0 * M_PI / 180.0;
    left.insertion = 0.100 + 0.001 * t;
    left.jaw = 30.0 * M_PI / 180.0;
    auto& right = cycle.record.arms[1];
    right.state = t >= 6.0 ? ArmState::fault : ArmState::engaged;
    right.published = right.state == ArmState::engaged;
    right.inverse_ran = right.published;
    right.inverse_status = lapsurgie::kinematics::Status::limited;
    right.theta2 = 10.0 * M_PI / 180.0;
    right.insertion = 0.120;
    cycle.record.any_fault_latched = t >= 6.0;
    recording.cycles.push_back(cycle);
  }
  rec::JournalEntry engage;
  engage.wall_ns = at(2.5);
  engage.kind = rec::JournalKind::operator_action;
  engage.arm = "left";
  engage.name = "engage";
  engage.message = "left engaged by the operator";
  rec::JournalEntry fault;
  fault.wall_ns = at(6.0);
  fault.kind = rec::JournalKind::fault;
  fault.arm = "right";
  fault.name = "master_stale";
  fault.message = "right master sample 32 ms old";
  recording.journal = {engage, fault};
  dr::RecordedTaskEvent grasp;
  grasp.wall_ns = at(7.0);
  grasp.kind = "grasp";
  grasp.arm = "left";
  grasp.ring = 2;
  recording.task_events = {grasp};
  // 30 frames, every 250 ms from 0.1 s (the last at 7.35 s: frozen after 7.85 s), in two files.
  for (int n = 0; n < 30; ++n) {
    dr::RecordedVideoFrame frame;
    frame.wall_ns = at(0.1 + 0.25 * n);
    frame.file = n < kFramesPerFile ? "video_0.mkv" : "video_1.mkv";
    frame.pts_ns = (n % kFramesPerFile) * kPtsStep;
    frame.source_sequence = static_cast<std::uint64_t>(n);
    frame.eye_width = kEyeWidth;
    frame.eye_height = kEyeHeight;
    recording.video_frames.push_back(frame);
  }
  return recording;
}

}  // namespace lapsurgie::review_test
