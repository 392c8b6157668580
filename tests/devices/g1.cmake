# tests/devices: the Unitree G1's own DDS topics, domains 180-193.
target_sources(lapsurgie_devices_tests PRIVATE g1_link_test.cpp bridge_link_test.cpp)
