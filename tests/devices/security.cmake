# tests/devices: the DDS-Security keystore (lapsurgie_security), unit tests
# with OpenSSL checking the files independently of the library.
find_package(OpenSSL REQUIRED)
add_executable(lapsurgie_security_tests security_keystore_test.cpp)
target_link_libraries(lapsurgie_security_tests PRIVATE
  lapsurgie_security OpenSSL::Crypto GTest::gtest_main)
lapsurgie_strict_warnings(lapsurgie_security_tests)
target_compile_options(lapsurgie_security_tests PRIVATE -Wno-dangling-else)
gtest_discover_tests(lapsurgie_security_tests TEST_PREFIX "unit.security."
                     PROPERTIES LABELS unit TIMEOUT 60)
