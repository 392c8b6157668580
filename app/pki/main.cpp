// lapsurgie-pki: the DDS-Security keystore of the console, the robot and the
// dVRK (docs/security.md, "Keystore (lapsurgie-pki)").
//
//   lapsurgie-pki init KEYSTORE
//   lapsurgie-pki add KEYSTORE ENCLAVE [--role console|robot|dvrk]
//   lapsurgie-pki revoke KEYSTORE ENCLAVE
//   lapsurgie-pki list KEYSTORE
//
// Exit status: 0 done, 1 refused or failed (stderr says which file and why), 2 usage.

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/devices/security/keystore.hpp"

namespace security = lapsurgie::devices::security;

namespace {

constexpr int exit_ok = 0;
constexpr int exit_refused = 1;
constexpr int exit_usage = 2;

const char* const usage_text =
    "usage: lapsurgie-pki init KEYSTORE\n"
    "       lapsurgie-pki add KEYSTORE ENCLAVE [--role console|robot|dvrk]\n"
    "       lapsurgie-pki revoke KEYSTORE ENCLAVE\n"
    "       lapsurgie-pki list KEYSTORE\n"
    "\n"
    "init    creates the identity and permissions CAs, the signed governance and the\n"
    "        enclaves console, robot and dvrk (refuses an existing keystore)\n"
    "add     a new enclave with a role's permissions (role defaults to the enclave's\n"
    "        name if it is console, robot or dvrk)\n"
    "revoke  removes an enclave and records it in KEYSTORE/revoked.txt\n"
    "list    every enclave: name, role, subject, serial, expiry, verification\n"
    "\n"
    "A ROS 2 node joins with ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce\n"
    "ROS_SECURITY_KEYSTORE=KEYSTORE ROS_SECURITY_ENCLAVE_OVERRIDE=/ENCLAVE.\n";

int usage(const char* problem) {
  if (problem != nullptr) std::fprintf(stderr, "lapsurgie-pki: %s\n", problem);
  std::fputs(usage_text, stderr);
  return exit_usage;
}

int failed(const lapsurgie::Error& error) {
  std::fprintf(stderr, "lapsurgie-pki: %s\n", error.message.c_str());
  return exit_refused;
}

int run_init(const std::string& keystore) {
  if (auto ok = security::init_keystore(keystore); !ok) return failed(ok.error());
  std::printf("keystore %s: identity CA, permissions CA, governance, enclaves", keystore.c_str());
  for (auto name : security::default_enclaves)
    std::printf(" /%.*s", static_cast<int>(name.size()), name.data());
  std::printf("\n");
  return exit_ok;
}

int run_add(const std::string& keystore, const std::string& enclave,
            const std::optional<std::string>& role_text) {
  std::optional<security::Role> role =
      role_text ? security::role_from(*role_text) : security::role_from(enclave);
  if (!role) {
    if (role_text) return usage(("unknown role '" + *role_text + "'").c_str());
    return usage(("enclave '" + enclave + "' needs --role console|robot|dvrk").c_str());
  }
  if (auto ok = security::add_enclave(keystore, enclave, *role); !ok) return failed(ok.error());
  std::printf("enclave /%s (role %s) added to %s\n", enclave.c_str(),
              security::role_name(*role).c_str(), keystore.c_str());
  return exit_ok;
}

int run_revoke(const std::string& keystore, const std::string& enclave) {
  auto revoked = security::revoke_enclave(keystore, enclave);
  if (!revoked) return failed(revoked.error());
  std::printf("enclave /%s removed; serial %s (%s) recorded in %s/revoked.txt\n", enclave.c_str(),
              revoked->serial.c_str(), revoked->subject.c_str(), keystore.c_str());
  std::fprintf(stderr,
               "lapsurgie-pki: WARNING: this keystore publishes no certificate revocation list.\n"
               "  Certificate %s (%s) stays valid until %s\n"
               "  for anyone who still holds a copy of its key.pem and permissions.p7s.\n"
               "  To shut it out, create a new keystore (lapsurgie-pki init NEW_KEYSTORE) and\n"
               "  deploy its enclaves to every participant: that replaces both CAs.\n",
               revoked->serial.c_str(), revoked->subject.c_str(), revoked->not_after.c_str());
  return exit_ok;
}

int run_list(const std::string& keystore) {
  auto enclaves = security::list_enclaves(keystore);
  if (!enclaves) return failed(enclaves.error());
  bool all_verified = true;
  for (const auto& e : *enclaves) {
    std::printf("%-12s role=%-7s subject=%s serial=%s not_after=%s %s\n", e.name.c_str(),
                security::role_name(e.role).c_str(), e.subject.c_str(), e.serial.c_str(),
                e.not_after.c_str(), e.verified ? "verified" : "NOT-VERIFIED");
    if (!e.verified) {
      std::fprintf(stderr, "lapsurgie-pki: enclave %s: %s\n", e.name.c_str(), e.problem.c_str());
      all_verified = false;
    }
  }
  return all_verified ? exit_ok : exit_refused;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::optional<std::string> role;
  std::vector<std::string> positional;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "-h" || args[i] == "--help") {
      std::fputs(usage_text, stdout);
      return exit_ok;
    }
    if (args[i] == "--role") {
      if (i + 1 >= args.size()) return usage("--role needs a value");
      role = args[++i];
    } else if (args[i].rfind("--role=", 0) == 0) {
      role = args[i].substr(7);
    } else if (args[i].rfind("-", 0) == 0) {
      return usage(("unknown option " + args[i]).c_str());
    } else {
      positional.push_back(args[i]);
    }
  }
  if (positional.empty()) return usage(nullptr);
  const std::string& command = positional[0];
  if (role && command != "add") return usage("--role belongs to 'add'");
  if (command == "init" && positional.size() == 2) return run_init(positional[1]);
  if (command == "add" && positional.size() == 3) return run_add(positional[1], positional[2], role);
  if (command == "revoke" && positional.size() == 3) return run_revoke(positional[1], positional[2]);
  if (command == "list" && positional.size() == 2) return run_list(positional[1]);
  return usage(("bad command line for '" + command + "'").c_str());
}
