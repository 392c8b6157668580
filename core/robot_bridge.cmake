# core: lapsurgie-g1-bridge's decisions (configuration, takeover, follow and
# hold, release) and the simulated G1, without DDS (docs/g1.md).
target_sources(lapsurgie_core PRIVATE
  src/robot/g1_bridge_config.cpp
  src/robot/g1_bridge_types.cpp
  src/robot/g1_bridge_controller.cpp
  src/robot/g1_bridge_arm.cpp
  ${LAPSURGIE_SHIPPED_BRIDGE_CONFIG_SOURCE}
)
target_sources(lapsurgie_core PRIVATE
  src/sim/simulated_g1.cpp
  src/sim/g1_patient_simulator.cpp
)
