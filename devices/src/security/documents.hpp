#pragma once
// The DDS-Security 1.1 documents of the keystore, in the shape SROS2 writes
// and Fast DDS 2.9's GovernanceParser/PermissionsParser read.

#include <string>
#include <vector>

#include "lapsurgie/devices/security/keystore.hpp"

namespace lapsurgie::devices::security::detail {

/// A role's DDS topic expressions (fnmatch patterns as Fast DDS matches them:
/// without FNM_PATHNAME, so '*' also matches '/').
struct RoleTopics {
  std::vector<std::string> publish, subscribe;
};
RoleTopics role_topics(Role role);

/// Domains 0–232, join access control, discovery/liveliness/RTPS and every
/// topic's metadata and data encrypted, read/write access control on.
std::string governance_xml();

/// `<grant name="/<enclave>">` for subject CN=/<enclave>, valid from
/// `not_before` to `not_after` ("%Y-%m-%dT%H:%M:%S"), allow rule of `role`
/// on domains 0–232, default DENY. Records the role in a leading comment.
std::string permissions_xml(const std::string& enclave, Role role, const std::string& not_before,
                            const std::string& not_after);

/// The role recorded by permissions_xml, if any.
std::optional<Role> role_of_permissions(const std::string& xml);
/// The first <subject_name> of a permissions document ("" if none).
std::string subject_of_permissions(const std::string& xml);

}  // namespace lapsurgie::devices::security::detail
