# Shipped data. The default instrument profile is also compiled into core
# (generated source below), so every tool has it without locating files.
set(LAPSURGIE_RESOURCES_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
set(LAPSURGIE_DEFAULT_PROFILE ${CMAKE_CURRENT_SOURCE_DIR}/instruments/artisential-fenestrated.json
    CACHE INTERNAL "")

file(READ ${LAPSURGIE_DEFAULT_PROFILE} LAPSURGIE_DEFAULT_PROFILE_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LAPSURGIE_DEFAULT_PROFILE})
configure_file(shipped_profiles.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_profiles.cpp @ONLY)
set(LAPSURGIE_SHIPPED_PROFILES_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_profiles.cpp
    CACHE INTERNAL "")
