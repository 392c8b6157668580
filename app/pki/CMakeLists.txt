# lapsurgie-pki: creates and maintains the DDS-Security keystore (docs/security.md).
add_executable(lapsurgie-pki main.cpp)
target_link_libraries(lapsurgie-pki PRIVATE lapsurgie_security)
lapsurgie_strict_warnings(lapsurgie-pki)
