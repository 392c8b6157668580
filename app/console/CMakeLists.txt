# lapsurgie-console: the surgeon console GUI (composition root of ui) and,
# with --headless, the teleoperation session alone. --demo starts
# lapsurgie-sim (and lapsurgie-g1-bridge) as children, so they are built with the console.
add_executable(lapsurgie-console main.cpp console_application.cpp headless.cpp gui_console.cpp session_setup.cpp child_program.cpp demo_patient_side.cpp robot_bridge_report.cpp
                                 video_setup.cpp video_monitor.cpp video_report.cpp gui_video.cpp
                                 calibration_setup.cpp demo_calibration.cpp gui_calibration.cpp calibration_cameras.cpp
                                 security_setup.cpp window_screenshot.cpp gui_study.cpp
                                 session_recording.cpp journaling_control.cpp gui_recording.cpp periodic_stats.cpp)
target_link_libraries(lapsurgie-console PRIVATE lapsurgie::ui lapsurgie::devices)
add_dependencies(lapsurgie-console lapsurgie-sim lapsurgie-g1-bridge)
lapsurgie_strict_warnings(lapsurgie-console)
