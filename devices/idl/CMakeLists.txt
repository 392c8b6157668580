# The ROS 2 message types of interfaces.md, generated at build time by
# Debian's fastddsgen (never committed). -typeros2 gives the type names ROS 2
# uses on the wire (geometry_msgs::msg::dds_::PoseStamped_); -cs because ROS
# member names differ from type names only in case (pose / Pose).
set(LAPSURGIE_IDL_FILES
  builtin_interfaces/msg/Time
  std_msgs/msg/Header
  std_msgs/msg/Bool
  geometry_msgs/msg/Point
  geometry_msgs/msg/Quaternion
  geometry_msgs/msg/Pose
  geometry_msgs/msg/PoseStamped
  sensor_msgs/msg/JointState
  sensor_msgs/msg/Joy
  crtk_msgs/msg/OperatingState
  lapsurgie_msgs/msg/ArmStatus
  lapsurgie_msgs/msg/ConsoleState
  lapsurgie_msgs/msg/BridgeArmState
  lapsurgie_msgs/msg/BridgeState
  lapsurgie_msgs/msg/BridgeRequest
  lapsurgie_msgs/msg/TaskEvent
  lapsurgie_msgs/msg/ArmLoopTelemetry
  lapsurgie_msgs/msg/LoopTelemetry
  lapsurgie_msgs/msg/MasterInput
  lapsurgie_msgs/msg/JournalEntry
  lapsurgie_msgs/msg/VideoFrame
)
# The Unitree G1's own types (docs/g1.md "Wire format"). Their IDL spells
# the dds_ module and the trailing _ already, so they are generated WITHOUT
# -typeros2, which would make them unitree_hg::msg::dds_::dds_::LowCmd__
# and never match the robot.
set(LAPSURGIE_UNITREE_IDL_FILES
  unitree_hg/msg/MotorCmd_
  unitree_hg/msg/LowCmd_
  unitree_hg/msg/MotorState_
  unitree_hg/msg/IMUState_
  unitree_hg/msg/LowState_
)
set(LAPSURGIE_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "ROS 2 IDL root (devices/idl)")
set(LAPSURGIE_IDL_FILES ${LAPSURGIE_IDL_FILES} CACHE INTERNAL "IDL files, without .idl")
set(LAPSURGIE_UNITREE_IDL_FILES ${LAPSURGIE_UNITREE_IDL_FILES}
    CACHE INTERNAL "unitree_hg IDL files (no -typeros2), without .idl")

set(generated_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(generated_sources)
# fastddsgen_idl(<list of IDL files without .idl> <extra fastddsgen options>)
# appends the generated sources to generated_sources.
function(fastddsgen_idl files)
  set(all_idl)
  foreach(idl IN LISTS files)
    list(APPEND all_idl ${CMAKE_CURRENT_SOURCE_DIR}/${idl}.idl)
  endforeach()
  set(sources ${generated_sources})
  foreach(idl IN LISTS files)
    get_filename_component(package_dir ${idl} DIRECTORY)
    get_filename_component(name ${idl} NAME)
    string(REPLACE "/" "_" work_name ${idl})
    # fastddsgen also regenerates every included file into its output
    # directory; each file gets a private work directory and only its own
    # outputs are copied, so parallel generations never write the same file.
    set(work_dir ${generated_root}/.work/${work_name})
    set(out_dir ${generated_root}/${package_dir})
    set(outputs ${out_dir}/${name}.h ${out_dir}/${name}.cxx
                ${out_dir}/${name}PubSubTypes.h ${out_dir}/${name}PubSubTypes.cxx)
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${work_dir} ${out_dir}
      COMMAND ${LAPSURGIE_FASTDDSGEN} -cs ${ARGN} -replace -I ${CMAKE_CURRENT_SOURCE_DIR}
              -d ${work_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${idl}.idl
      COMMAND ${CMAKE_COMMAND} -E copy_if_different
              ${work_dir}/${name}.h ${work_dir}/${name}.cxx
              ${work_dir}/${name}PubSubTypes.h ${work_dir}/${name}PubSubTypes.cxx ${out_dir}
      DEPENDS ${all_idl}
      COMMENT "fastddsgen ${idl}.idl"
      VERBATIM)
    list(APPEND sources ${out_dir}/${name}.cxx ${out_dir}/${name}PubSubTypes.cxx)
  endforeach()
  set(generated_sources ${sources} PARENT_SCOPE)
endfunction()
fastddsgen_idl("${LAPSURGIE_IDL_FILES}" -typeros2)
fastddsgen_idl("${LAPSURGIE_UNITREE_IDL_FILES}")

# Generated code is third-party style: built without the project's warnings.
add_library(lapsurgie_dds_types STATIC ${generated_sources})
target_include_directories(lapsurgie_dds_types SYSTEM PUBLIC ${generated_root})
target_link_libraries(lapsurgie_dds_types PUBLIC fastrtps fastcdr)
target_compile_options(lapsurgie_dds_types PRIVATE -w)
set_target_properties(lapsurgie_dds_types PROPERTIES POSITION_INDEPENDENT_CODE ON)
