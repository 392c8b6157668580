# tests/interop: an independent DDS peer (Debian's Eclipse Cyclone DDS 0.10,
# the implementation the Unitree G1 runs) built from the console's own IDL
# (devices/idl), playing dVRK's ROS 2 stack; and a wire-compatibility test
# of it against a small Fast DDS counterpart built from the console's
# fastddsgen types. README.md describes the peer.
enable_language(C)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(CycloneDDS 0.10 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_program(LAPSURGIE_IDLC idlc)
if(NOT LAPSURGIE_IDLC)
  message(FATAL_ERROR "idlc (Cyclone DDS IDL compiler) not found: install Debian's cyclonedds-tools")
endif()

# idlc's C output of every console IDL file, at build time into the build
# tree (never committed). -t leaves out the XTypes type information (as
# rmw_cyclonedds does); -b keeps the package/msg/ layout so the generated
# headers include each other as "std_msgs/msg/Header.h".
# The unitree_hg IDL (devices/idl's LAPSURGIE_UNITREE_IDL_FILES) spells the
# dds_ module itself, so idlc's names are already the robot's
# (unitree_hg::msg::dds_::LowCmd_); the G1 peer uses them as they come.
set(cyclone_root ${CMAKE_CURRENT_BINARY_DIR}/cyclone_generated)
set(cyclone_idl_files ${LAPSURGIE_IDL_FILES} ${LAPSURGIE_UNITREE_IDL_FILES})
set(all_idl)
foreach(idl IN LISTS cyclone_idl_files)
  list(APPEND all_idl ${LAPSURGIE_IDL_DIR}/${idl}.idl)
endforeach()
set(cyclone_sources)
foreach(idl IN LISTS cyclone_idl_files)
  get_filename_component(package_dir ${idl} DIRECTORY)
  add_custom_command(
    OUTPUT ${cyclone_root}/${idl}.c ${cyclone_root}/${idl}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_root}/${package_dir}
    COMMAND ${LAPSURGIE_IDLC} -t -f case-sensitive -I ${LAPSURGIE_IDL_DIR} -b ${LAPSURGIE_IDL_DIR}
            -o ${cyclone_root} ${LAPSURGIE_IDL_DIR}/${idl}.idl
    DEPENDS ${all_idl} ${LAPSURGIE_IDLC}
    COMMENT "idlc ${idl}.idl"
    VERBATIM)
  list(APPEND cyclone_sources ${cyclone_root}/${idl}.c)
endforeach()

# Generated code is third-party style: built without the project's warnings.
add_library(lapsurgie_cyclone_types STATIC ${cyclone_sources})
target_include_directories(lapsurgie_cyclone_types SYSTEM PUBLIC ${cyclone_root})
target_link_libraries(lapsurgie_cyclone_types PUBLIC CycloneDDS::ddsc)
target_compile_options(lapsurgie_cyclone_types PRIVATE -w)
set_target_properties(lapsurgie_cyclone_types PROPERTIES C_STANDARD 11 C_EXTENSIONS OFF)

add_executable(lapsurgie-cyclone-peer
  peer/cyclone_peer.c
  peer/peer_dds.c
  peer/peer_record.c
  peer/peer_report.c
  peer/peer_scenario.c
  peer/peer_echo.c
  peer/peer_rogue.c)
target_link_libraries(lapsurgie-cyclone-peer PRIVATE lapsurgie_cyclone_types CycloneDDS::ddsc
                                                     Threads::Threads m)
target_compile_definitions(lapsurgie-cyclone-peer PRIVATE _POSIX_C_SOURCE=200809L
                           LAPSURGIE_PEER_VERSION="${PROJECT_VERSION}")
set_target_properties(lapsurgie-cyclone-peer PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                                                        C_EXTENSIONS OFF)
lapsurgie_strict_warnings(lapsurgie-cyclone-peer)

# The Fast DDS side of the wire test: the console's generated types.
add_executable(lapsurgie-fastdds-counterpart fastdds_counterpart.cpp)
target_link_libraries(lapsurgie-fastdds-counterpart PRIVATE lapsurgie_dds_types fastrtps fastcdr)
lapsurgie_strict_warnings(lapsurgie-fastdds-counterpart)

find_program(LAPSURGIE_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME integration.interop.cyclone_vs_fastdds_types
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_vs_fastdds.py
                 --peer $<TARGET_FILE:lapsurgie-cyclone-peer>
                 --counterpart $<TARGET_FILE:lapsurgie-fastdds-counterpart>
                 --domain 201
                 --work-dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone_vs_fastdds)
# Timing matters (500 Hz masters, latencies): nothing else runs beside it.
set_tests_properties(integration.interop.cyclone_vs_fastdds_types PROPERTIES
                     LABELS integration TIMEOUT 300 RUN_SERIAL TRUE)

# lapsurgie-g1-peer: plays a Unitree G1 at the joint level on one domain and
# the console on another, for the bridge's integration tests.
# Its CRC is its own (g1_peer/g1_crc.c), never the project's C++ code.
find_package(cJSON CONFIG REQUIRED)
add_executable(lapsurgie-g1-peer
  g1_peer/g1_main.c
  g1_peer/g1_loop.c
  g1_peer/g1_script.c
  g1_peer/g1_motion.c
  g1_peer/g1_crc.c
  g1_peer/g1_robot.c
  g1_peer/g1_echo.c
  g1_peer/g1_dds.c
  g1_peer/g1_listen.c
  g1_peer/g1_json.c
  g1_peer/g1_report.c)
target_link_libraries(lapsurgie-g1-peer PRIVATE lapsurgie_cyclone_types CycloneDDS::ddsc cjson
                                                Threads::Threads m)
target_compile_definitions(lapsurgie-g1-peer PRIVATE _POSIX_C_SOURCE=200809L
                           LAPSURGIE_PEER_VERSION="${PROJECT_VERSION}")
set_target_properties(lapsurgie-g1-peer PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                                                   C_EXTENSIONS OFF)
lapsurgie_strict_warnings(lapsurgie-g1-peer)

# Two peers against each other: the G1 and a trivial bridge (--echo-arm-sdk).
add_test(NAME integration.interop.g1_peer_selftest
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/g1_peer_selftest.py
                 --peer $<TARGET_FILE:lapsurgie-g1-peer>
                 --robot-domain 205 --console-domain 206
                 --work-dir ${CMAKE_CURRENT_BINARY_DIR}/g1_peer_selftest
                 --crc-vectors ${PROJECT_SOURCE_DIR}/tests/fixtures/g1/crc_vectors.json)
set_tests_properties(integration.interop.g1_peer_selftest PROPERTIES LABELS integration TIMEOUT 60)
