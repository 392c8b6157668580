#pragma once
// DDS-Security for a participant (docs/security.md): the properties that load
// Fast DDS's builtin plugins (PKI-DH authentication, Access-Permissions,
// AES-GCM-GMAC encryption) with the files of one enclave of an SROS2
// keystore, checked before Fast DDS sees them.

#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <string>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::devices::dds {

/// The properties of `enclave` of `keystore`; refused (file and rule named)
/// if a file is missing, unreadable, or the private key is not 0600.
Expected<eprosima::fastrtps::rtps::PropertyPolicy> security_properties(const std::string& keystore,
                                                                        const std::string& enclave);

}  // namespace lapsurgie::devices::dds
