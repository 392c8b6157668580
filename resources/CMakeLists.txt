# Shipped data. The default instrument profile and the default console
# configuration are also compiled into core (generated sources below), so every
# tool has them without locating files.
set(LAPSURGIE_RESOURCES_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
set(LAPSURGIE_DEFAULT_PROFILE ${CMAKE_CURRENT_SOURCE_DIR}/instruments/artisential-fenestrated.json
    CACHE INTERNAL "")

file(READ ${LAPSURGIE_DEFAULT_PROFILE} LAPSURGIE_DEFAULT_PROFILE_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LAPSURGIE_DEFAULT_PROFILE})
configure_file(shipped_profiles.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_profiles.cpp @ONLY)
set(LAPSURGIE_SHIPPED_PROFILES_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_profiles.cpp
    CACHE INTERNAL "")

# Default console configuration (schema: config/README.md) and the simulator's
# trainer box it matches.
set(LAPSURGIE_DEFAULT_CONFIG ${CMAKE_CURRENT_SOURCE_DIR}/config/console-default.json CACHE INTERNAL "")
set(LAPSURGIE_TRAINER_BOX ${CMAKE_CURRENT_SOURCE_DIR}/trainer/trainer-box.json CACHE INTERNAL "")
file(READ ${LAPSURGIE_DEFAULT_CONFIG} LAPSURGIE_DEFAULT_CONFIG_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LAPSURGIE_DEFAULT_CONFIG})
configure_file(shipped_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_config.cpp @ONLY)
set(LAPSURGIE_SHIPPED_CONFIG_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_config.cpp
    CACHE INTERNAL "")

# The simulator's trainer box, compiled in as well (lapsurgie::sim::shipped_trainer_box()),
# so lapsurgie-sim runs without the source tree.
file(READ ${LAPSURGIE_TRAINER_BOX} LAPSURGIE_TRAINER_BOX_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LAPSURGIE_TRAINER_BOX})
configure_file(shipped_trainer_box.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_trainer_box.cpp @ONLY)
set(LAPSURGIE_SHIPPED_TRAINER_BOX_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_trainer_box.cpp
    CACHE INTERNAL "")
include(calibration.cmake)
include(g1_bridge.cmake)
include(robots.cmake)
