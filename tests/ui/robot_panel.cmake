# robot: the Robot panel (the G1 bridge's state and requests): its display
# mapping, and the panel with a RecordingControl.
target_sources(lapsurgie_gui_tests PRIVATE robot_states.hpp test_robot_display.cpp test_robot_panel.cpp)
lapsurgie_gui_test(NAME gui.robot_panel_display CLASS RobotDisplayTest)
lapsurgie_gui_test(NAME gui.robot_panel CLASS RobotPanelTest)
