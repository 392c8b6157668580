# robot: the Robot panel (a Unitree G1 through lapsurgie-g1-bridge, docs/g1.md).
target_sources(lapsurgie_ui PRIVATE
  include/lapsurgie/ui/robot_display.hpp
  include/lapsurgie/ui/robot_panel.hpp
  src/joint_bar.cpp
  src/joint_bar.hpp
  src/robot_arm_column.cpp
  src/robot_arm_column.hpp
  src/robot_display.cpp
  src/robot_panel.cpp
)
