#pragma once
// The DDS-Security keystore (docs/security.md, "Keystore"): SROS2's layout, so
// a ROS 2 node joins with ROS_SECURITY_KEYSTORE=<ks> and
// ROS_SECURITY_ENCLAVE_OVERRIDE=/<enclave>. Two CAs (identity, permissions),
// one signed governance document, one enclave directory per participant with
// its certificate, key and signed permissions. Plain C++; OpenSSL is private.
//
//   KEYSTORE/public/{identity_ca,permissions_ca,ca}.cert.pem
//   KEYSTORE/private/{identity_ca,permissions_ca,ca}.key.pem     (0600, dir 0700)
//   KEYSTORE/enclaves/governance.{xml,p7s}
//   KEYSTORE/enclaves/<name>/{cert.pem, key.pem, identity_ca.cert.pem,
//        permissions_ca.cert.pem, governance.p7s, permissions.xml, permissions.p7s}
//   KEYSTORE/revoked.txt                                         (after a revoke)

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::devices::security {

/// What a participant may publish and subscribe (its permissions document).
enum class Role { console, robot, dvrk };

[[nodiscard]] std::string role_name(Role role);
[[nodiscard]] std::optional<Role> role_from(std::string_view name);

/// An enclave's files, absolute paths (what Fast DDS's builtin plugins read;
/// prefix "file://" for the dds.sec.* properties).
struct EnclaveFiles {
  std::string identity_ca;     ///< enclaves/<name>/identity_ca.cert.pem
  std::string cert;            ///< enclaves/<name>/cert.pem
  std::string key;             ///< enclaves/<name>/key.pem
  std::string permissions_ca;  ///< enclaves/<name>/permissions_ca.cert.pem
  std::string governance;      ///< enclaves/<name>/governance.p7s
  std::string permissions;     ///< enclaves/<name>/permissions.p7s
};

/// One enclave as `lapsurgie-pki list` shows it.
struct EnclaveInfo {
  std::string name;       ///< "dvrk" (ROS enclave "/dvrk")
  Role role = Role::console;
  std::string subject;    ///< RFC 2253, "CN=/dvrk"
  std::string serial;     ///< hexadecimal
  std::string not_after;  ///< "2035-05-01T12:00:00Z"
  bool verified = false;  ///< chain to the identity CA, both signatures, subject = grant
  std::string problem;    ///< why not verified (empty if verified)
};

/// The enclaves `init_keystore` creates, each with the role of its name.
inline constexpr std::string_view default_enclaves[] = {"console", "robot", "dvrk"};

/// True if `dir` holds a keystore (either CA or the governance is there).
[[nodiscard]] bool is_keystore(const std::string& dir);

/// Creates the two CAs, the signed governance and the enclaves console, robot
/// and dvrk. Refuses a directory that already holds a keystore.
Expected<bool> init_keystore(const std::string& dir);

/// A new enclave `name` ([A-Za-z0-9_]{1,64}) with `role`'s permissions,
/// certified by the identity CA, permissions signed by the permissions CA.
/// Refuses an enclave that exists.
Expected<bool> add_enclave(const std::string& dir, const std::string& name, Role role);

/// Removes the enclave's directory and appends its serial and subject to
/// KEYSTORE/revoked.txt. No CRL is written (Fast DDS 2.9.1 could read one
/// through dds.sec.auth.builtin.PKI-DH.identity_crl; not done yet): the
/// certificate stays valid for whoever still holds its key until the CAs are
/// replaced (a new keystore). Returns what was revoked.
Expected<EnclaveInfo> revoke_enclave(const std::string& dir, const std::string& name);

/// Every enclave of the keystore, sorted by name, each checked.
Expected<std::vector<EnclaveInfo>> list_enclaves(const std::string& dir);

/// Checks an enclave is complete and readable (regular files; key.pem not
/// group/world accessible) and returns its files' absolute paths.
Expected<EnclaveFiles> enclave_files(const std::string& keystore, const std::string& enclave);

}  // namespace lapsurgie::devices::security
