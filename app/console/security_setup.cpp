#include "security_setup.hpp"

#include <stdlib.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "lapsurgie/devices/security/keystore.hpp"
#include "session_setup.hpp"

namespace lapsurgie::app {

Expected<std::unique_ptr<DemoKeystore>> DemoKeystore::create() {
  // In the user's runtime directory where there is one (tmpfs, 0700): the
  // demo's private keys never reach a disk that outlives the session.
  const char* runtime = std::getenv("XDG_RUNTIME_DIR");
  std::error_code ec;
  const std::filesystem::path parent =
      runtime != nullptr && std::filesystem::is_directory(runtime, ec) ? runtime : std::filesystem::temp_directory_path(ec);
  std::string pattern = (parent / "lapsurgie-demo-keystore-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    return Error{"cannot create the demo's keystore directory under " + parent.string()};
  }
  std::unique_ptr<DemoKeystore> keystore(new DemoKeystore(pattern));
  // mkdtemp made it 0700; init fills it (refuses a non-empty directory).
  const std::string store = pattern + "/keystore";
  if (auto made = devices::security::init_keystore(store); !made) {
    return Error{"the demo's keystore: " + made.error().message};
  }
  keystore->directory_ = store;
  return keystore;
}

DemoKeystore::~DemoKeystore() {
  std::error_code ec;
  std::filesystem::remove_all(std::filesystem::path(directory_).parent_path(), ec);
}

Expected<SecurityPlan> plan_security(const SessionArguments& arguments, devices::SessionOptions& options) {
  SecurityPlan plan;
  std::string keystore = arguments.security_keystore.value_or(options.config.security.keystore);
  if (arguments.insecure) keystore.clear();
  if (keystore.empty() && arguments.demo && !arguments.insecure) {
    auto demo = DemoKeystore::create();
    if (!demo) return demo.error();
    plan.demo = std::move(demo).value();
    keystore = plan.demo->directory();
  }
  if (!keystore.empty()) {
    plan.secured = true;
    plan.keystore = keystore;
    plan.enclave = options.config.security.enclave;
    options.dds.security_keystore = plan.keystore;
    options.dds.security_enclave = plan.enclave;
    return plan;
  }
  options.dds.security_keystore.clear();
  if (master_spec(arguments) == "dvrk" && !arguments.insecure) {
    return Error{
        "refusing to start a dVRK master over plain DDS: any computer on the network could then move the robot "
        "or fake the pedals. Give --security KEYSTORE (made with lapsurgie-pki init; docs/security.md), set "
        "security.keystore in the configuration, or knowingly --insecure"};
  }
  plan.why_unsecured = arguments.insecure ? "--insecure: plain DDS, as asked"
                                          : "no keystore (--security or security.keystore): plain DDS";
  return plan;
}

std::vector<std::string> patient_side_security_arguments(const SecurityPlan& plan) {
  if (!plan.secured) return {};
  return {"--security", plan.keystore};
}

nlohmann::json security_json(const SecurityPlan& plan) {
  nlohmann::json out;
  out["secured"] = plan.secured;
  if (plan.secured) {
    out["keystore"] = plan.keystore;
    out["enclave"] = plan.enclave;
    out["demo_keystore"] = static_cast<bool>(plan.demo);
  } else {
    out["banner"] = "UNSECURED LINK";
    out["why"] = plan.why_unsecured;
  }
  return out;
}

std::string security_warning(const SecurityPlan& plan) {
  if (plan.secured) return {};
  return "UNSECURED LINK: " + plan.why_unsecured +
         ". Any participant on the DDS domain can read the commands, command the robot or fake its state.";
}

}  // namespace lapsurgie::app
