# core: the Unitree G1: low-level messages and CRC, arm kinematics.
target_sources(lapsurgie_core PRIVATE src/robot/g1_low_level.cpp)
# G1 arm kinematics: urdfdom reads the URDF, orocos-kdl evaluates the chains
# (Debian's liburdfdom-dev, liborocos-kdl-dev; no ROS). Private to core.
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
target_sources(lapsurgie_core PRIVATE
  src/robot/g1_kdl_urdf.cpp
  src/robot/g1_arm_model.cpp
  src/robot/g1_arm_ik.cpp
  src/tools/g1_kin_protocol.cpp
  ${LAPSURGIE_SHIPPED_G1_URDF_SOURCE}
)
target_link_libraries(lapsurgie_core PRIVATE urdfdom::urdfdom_model ${orocos_kdl_LIBRARIES})
