# tests/core: lapsurgie-g1-bridge's decisions and the simulated G1 (docs/g1.md).
target_sources(lapsurgie_core_tests PRIVATE
  robot_bridge_config_test.cpp
  robot_bridge_takeover_test.cpp
  robot_bridge_holds_test.cpp
  sim_g1_test.cpp
)
