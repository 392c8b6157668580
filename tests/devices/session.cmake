# tests/devices: the console session with every thread it starts (the loop,
# the publisher, the robot link's DDS threads, a master stream) driven as the
# GUI drives it; the ThreadSanitizer run's session test. Domain 100.
target_sources(lapsurgie_devices_tests PRIVATE teleop_session_test.cpp)
