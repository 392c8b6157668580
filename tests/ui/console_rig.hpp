#pragma once
// A whole console for GUI tests, made of real parts: a TeleopSession (real
// loop thread, real Fast DDS on loopback) driven by the interactive master,
// and a patient side in this process (PatientSideLink) that echoes every
// command as the measured pose — a perfect robot — until told to go quiet.
#include <array>
#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <memory>
#include <thread>

#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/interactive_master.hpp"
#include "lapsurgie/devices/teleop_session.hpp"

namespace lapsurgie::gui_test {

class ConsoleRig {
 public:
  /// Own DDS domain per test class (170 + n), loopback only. The rig has no
  /// video: the session's video supervision is off unless `adjust` (called
  /// on the session's options before it is created) turns it on.
  explicit ConsoleRig(int domain_id, const std::function<void(devices::SessionOptions&)>& adjust = {});
  ~ConsoleRig();

  [[nodiscard]] devices::TeleopSession& session() const { return *session_; }
  [[nodiscard]] const std::shared_ptr<devices::InteractiveHands>& hands() const { return hands_; }
  /// False: the patient side stops publishing (the link is lost); true: resumes.
  void set_robot_publishing(bool publishing) { publishing_ = publishing; }
  [[nodiscard]] bool started() const { return session_ != nullptr; }
  [[nodiscard]] const std::string& problem() const { return problem_; }

 private:
  void run_patient_side();

  std::string problem_;
  std::shared_ptr<devices::InteractiveHands> hands_;
  std::unique_ptr<devices::TeleopSession> session_;
  std::unique_ptr<devices::dds::PatientSideLink> patient_;
  std::array<std::atomic<bool>, 2> commanded_{};
  std::mutex commands_mutex_;
  std::array<Eigen::Isometry3d, 2> last_command_;
  std::atomic<bool> publishing_{true};
  std::atomic<bool> stop_{false};
  std::thread patient_thread_;
};

}  // namespace lapsurgie::gui_test
