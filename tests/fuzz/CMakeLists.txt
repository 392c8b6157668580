# libFuzzer targets (the fuzz preset, clang): one per input the console
# takes from outside. See README.md here for what each covers.
set(LAPSURGIE_FUZZ_CORE_TARGETS
  console_config instrument_profile trainer_box boards calibration_files calibration_inputs
  kin_lines replay_lines timestamp_strip study_csv stereo_camera)
set(LAPSURGIE_FUZZ_DDS_TARGETS dds_master dds_robot dds_patient_side dds_g1)

# The devices conversions the DDS links apply, without the links themselves
# (no participant, no GStreamer): the same sources devices builds.
set(devices_dir ${PROJECT_SOURCE_DIR}/devices)
add_library(lapsurgie_fuzz_dds STATIC
  ${devices_dir}/src/dds/messages.cpp
  ${devices_dir}/src/dds/conversions.cpp
  ${devices_dir}/src/dds/bridge_conversions.cpp
  ${devices_dir}/src/dds/g1_conversions.cpp
  ${devices_dir}/src/dds/raw_bool_type.cpp)
target_include_directories(lapsurgie_fuzz_dds PUBLIC ${devices_dir}/include ${devices_dir}/src/dds)
target_link_libraries(lapsurgie_fuzz_dds PUBLIC lapsurgie::core lapsurgie_dds_types fastrtps fastcdr)

configure_file(fuzz_paths.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/fuzz_paths.hpp @ONLY)

function(lapsurgie_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  lapsurgie_strict_warnings(fuzz_${name})
endfunction()

foreach(name IN LISTS LAPSURGIE_FUZZ_CORE_TARGETS)
  lapsurgie_fuzz_target(${name} lapsurgie::core)
endforeach()
foreach(name IN LISTS LAPSURGIE_FUZZ_DDS_TARGETS)
  lapsurgie_fuzz_target(${name} lapsurgie_fuzz_dds)
endforeach()

# Writes the DDS targets' seeds (samples serialised with the generated
# types) into a corpus directory: README.md "Corpora".
add_executable(fuzz_make_dds_seeds make_dds_seeds.cpp)
target_link_libraries(fuzz_make_dds_seeds PRIVATE lapsurgie_fuzz_dds)

set(fuzz_targets)
foreach(name IN LISTS LAPSURGIE_FUZZ_CORE_TARGETS LAPSURGIE_FUZZ_DDS_TARGETS)
  list(APPEND fuzz_targets fuzz_${name})
endforeach()
add_custom_target(lapsurgie_fuzz DEPENDS ${fuzz_targets})
