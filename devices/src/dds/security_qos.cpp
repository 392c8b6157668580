#include "security_qos.hpp"

#include "lapsurgie/devices/security/keystore.hpp"

namespace lapsurgie::devices::dds {

Expected<eprosima::fastrtps::rtps::PropertyPolicy> security_properties(const std::string& keystore,
                                                                        const std::string& enclave) {
  auto files = security::enclave_files(keystore, enclave);
  if (!files) return Error{"DDS-Security: " + files.error().message};
  eprosima::fastrtps::rtps::PropertyPolicy policy;
  auto& props = policy.properties();
  const auto add = [&props](const char* name, const std::string& value) { props.emplace_back(name, value); };
  const auto file = [](const std::string& path) { return "file://" + path; };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", file(files->identity_ca));
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(files->cert));
  add("dds.sec.auth.builtin.PKI-DH.private_key", file(files->key));
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(files->permissions_ca));
  add("dds.sec.access.builtin.Access-Permissions.governance", file(files->governance));
  add("dds.sec.access.builtin.Access-Permissions.permissions", file(files->permissions));
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  return policy;
}

}  // namespace lapsurgie::devices::dds
