# The shipped lapsurgie-g1-bridge configuration (mounts, gains, timeouts),
# compiled into core (lapsurgie::robot::default_bridge_config()), so the bridge
# runs without the source tree.
set(LAPSURGIE_BRIDGE_CONFIG ${CMAKE_CURRENT_SOURCE_DIR}/robots/g1-bridge.json CACHE INTERNAL "")
file(READ ${LAPSURGIE_BRIDGE_CONFIG} LAPSURGIE_BRIDGE_CONFIG_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LAPSURGIE_BRIDGE_CONFIG})
configure_file(shipped_bridge_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_bridge_config.cpp @ONLY)
set(LAPSURGIE_SHIPPED_BRIDGE_CONFIG_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_bridge_config.cpp
    CACHE INTERNAL "")
