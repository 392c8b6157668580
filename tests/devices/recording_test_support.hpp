#pragma once
// Helpers of the recorder and reader tests: a temporary directory, telemetry
// records whose every field is distinctive, and the settings of a recorder
// that has no DDS domain at all (an invalid domain id: its DDS topics are
// not recorded, everything else is).

#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "lapsurgie/devices/recording/session_recorder.hpp"

namespace lapsurgie::devices::recording::testing {

class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "lapsurgie-recording-test-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// The loop clock's zero on the system clock in these tests.
inline constexpr std::int64_t kLoopZeroWallNs = 1'766'000'000'123'456'789;
inline std::int64_t loop_to_wall(double t) { return kLoopZeroWallNs + static_cast<std::int64_t>(t * 1e9); }

/// A record of cycle `k` with every field set from a seeded generator (padding zero).
inline teleop::TelemetryRecord distinctive_record(std::uint64_t k, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> real(-3.0, 3.0);
  auto flag = [&] { return (rng() & 1u) != 0; };
  auto i8 = [&] { return static_cast<std::int8_t>(static_cast<int>(rng() % 3) - 1); };
  teleop::TelemetryRecord r;
  std::memset(static_cast<void*>(&r), 0, sizeof r);
  r.t = 0.001 * static_cast<double>(k);
  r.lateness = real(rng);
  r.compute = real(rng);
  r.cycle = k;
  r.events = static_cast<std::uint32_t>(rng() % 7);
  r.missed_deadlines = rng() % 1000;
  r.scale = real(rng);
  r.pedals.clutch = flag();
  r.pedals.operator_present = flag();
  r.pedals.camera = flag();
  r.pedals.clutch_taps = static_cast<std::uint32_t>(rng() % 50);
  r.robot = static_cast<teleop::RobotOperatingState>(rng() % 3);
  r.any_fault_latched = flag();
  for (std::size_t i = 0; i < 2; ++i) {
    teleop::ArmTelemetry& a = r.arms[i];
    a.state = static_cast<teleop::ArmState>(rng() % 5);
    a.published = flag();
    a.fresh = flag();
    a.speed_clamped = flag();
    a.inverse_ran = flag();
    a.inverse_status = static_cast<kinematics::Status>(rng() % 4);
    a.theta1 = real(rng);
    a.theta2 = real(rng);
    a.insertion = real(rng);
    a.position_residual = real(rng);
    a.orientation_residual = real(rng);
    a.jaw = real(rng);
    a.tracking_valid = flag();
    a.tracking_position_error = real(rng);
    a.tracking_orientation_error = real(rng);
    a.orientation_mode = static_cast<teleop::OrientationMode>(rng() % 3);
    a.master_fresh = flag();
    a.robot_link_up = flag();
    a.master_age = real(rng);
    a.measured_age = real(rng);
    a.master_stamp_ns = static_cast<std::int64_t>(rng() >> 2);
    for (double& v : a.command_ee_position) v = real(rng);
    for (double& v : a.command_ee_quaternion_xyzw) v = real(rng);
    for (double& v : a.command_tt_position) v = real(rng);
    for (double& v : a.command_tt_quaternion_xyzw) v = real(rng);
    teleop::ArmCycleInputs& in = r.inputs.arms[i];
    in.master_posted = rng() % 100000;
    in.engage = i8();
    in.measured = flag();
    in.measured_t = real(rng);
    in.measured_has_pose = flag();
    for (double& v : in.measured_position) v = real(rng);
    for (double& v : in.measured_quaternion_xyzw) v = real(rng);
    in.link_lost = flag();
    in.link_lost_t = real(rng);
    in.rcm_calibration = flag();
    in.second_writer = flag();
    in.second_writer_t = real(rng);
  }
  teleop::CycleInputs& in = r.inputs;
  in.taken = flag();
  in.acknowledge = flag();
  in.scale_requested = flag();
  in.scale = real(rng);
  in.absolute_orientation = i8();
  in.robot_state = i8();
  in.readiness = static_cast<std::int8_t>(static_cast<int>(rng() % 5) - 1);
  in.base_T_cam = flag();
  for (double& v : in.base_T_cam_position) v = real(rng);
  for (double& v : in.base_T_cam_quaternion_xyzw) v = real(rng);
  in.internal_error = flag();
  in.internal_error_t = real(rng);
  in.frame_presented = flag();
  in.frame_presented_t = real(rng);
  return r;
}

/// Options for `dir` on DDS domain `domain_id` (loopback only); an invalid
/// domain (e.g. 999) gives a recorder without DDS topics.
inline RecorderOptions options_for(const std::filesystem::path& dir, int domain_id) {
  RecorderOptions o;
  o.directory = dir;
  o.dds.domain_id = domain_id;
  o.dds.loopback_only = true;
  o.loop_to_wall = loop_to_wall;
  o.min_free_bytes = 1024 * 1024;
  return o;
}

inline std::unique_ptr<SessionRecorder> start_recorder(RecorderOptions options,
                                                       const teleop::TeleopLoopThread::Telemetry& ring) {
  auto started = SessionRecorder::start(std::move(options), ring);
  if (!started) throw std::runtime_error(started.error().message);
  return std::move(started).value();
}

}  // namespace lapsurgie::devices::recording::testing
