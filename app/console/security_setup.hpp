#pragma once
// Whether the session's robot link is secured (docs/security.md): a keystore
// from --security or the configuration, the demo's own private keystore, or
// plain DDS — refused with a dVRK master unless --insecure, and then said as
// UNSECURED LINK on stderr, in the window, the HUD and the report.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "console_options.hpp"
#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/teleop_session.hpp"

namespace lapsurgie::app {

/// A keystore made for one demo run in a private directory (0700), removed
/// with this object.
class DemoKeystore {
 public:
  static Expected<std::unique_ptr<DemoKeystore>> create();
  ~DemoKeystore();
  DemoKeystore(const DemoKeystore&) = delete;
  DemoKeystore& operator=(const DemoKeystore&) = delete;
  [[nodiscard]] const std::string& directory() const { return directory_; }

 private:
  explicit DemoKeystore(std::string directory) : directory_(std::move(directory)) {}
  std::string directory_;
};

struct SecurityPlan {
  bool secured = false;
  std::string keystore;  ///< when secured
  std::string enclave;   ///< when secured
  std::string why_unsecured;           ///< when not
  std::shared_ptr<DemoKeystore> demo;  ///< the demo's own keystore, if it made one
};

/// Decides and applies the plan to `options.dds` (and the video's SRTP):
/// --security, else the configuration's security.keystore, else with --demo
/// a new private keystore; otherwise plain DDS, refused for a dVRK master
/// without --insecure.
Expected<SecurityPlan> plan_security(const SessionArguments& arguments, devices::SessionOptions& options);

/// The words the patient-side programs take to join it: {"--security", DIR} or {}.
std::vector<std::string> patient_side_security_arguments(const SecurityPlan& plan);

/// "security": {"secured": true, "keystore": …, "enclave": …} or
/// {"secured": false, "banner": "UNSECURED LINK", "why": …}.
nlohmann::json security_json(const SecurityPlan& plan);

/// For people: "UNSECURED LINK: …" (empty when secured).
std::string security_warning(const SecurityPlan& plan);

}  // namespace lapsurgie::app
