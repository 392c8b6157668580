# tests/core: the Unitree G1.
target_sources(lapsurgie_core_tests PRIVATE robot_g1_low_level_test.cpp)
# The G1's arm kinematics: URDF chains, FK, Jacobian (robot_g1_model_test) and IK.
target_sources(lapsurgie_core_tests PRIVATE robot_g1_model_test.cpp robot_g1_ik_test.cpp)
