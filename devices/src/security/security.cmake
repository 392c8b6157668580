# devices/security: the DDS-Security keystore (docs/security.md, "Keystore"):
# CAs, certificates and signed governance/permissions documents. OpenSSL's
# C library stays private; no Qt, no Fast DDS.
find_package(OpenSSL REQUIRED)
add_library(lapsurgie_security STATIC
  ${CMAKE_CURRENT_LIST_DIR}/keystore.cpp
  ${CMAKE_CURRENT_LIST_DIR}/documents.cpp
  ${CMAKE_CURRENT_LIST_DIR}/openssl_util.cpp
)
target_include_directories(lapsurgie_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(lapsurgie_security PUBLIC lapsurgie::core PRIVATE OpenSSL::Crypto)
lapsurgie_strict_warnings(lapsurgie_security)
target_link_libraries(lapsurgie_devices PUBLIC lapsurgie_security)
