# lapsurgie-g1-bridge: console servo_cp → Unitree G1 rt/arm_sdk (docs/g1.md). No Qt.
find_package(Threads REQUIRED)
add_executable(lapsurgie-g1-bridge
  main.cpp
  bridge_options.cpp
  bridge_loop.cpp
  bridge_report.cpp
  ../sim/shutdown_signal.cpp
  ../common/loop_thread.cpp
)
target_link_libraries(lapsurgie-g1-bridge PRIVATE lapsurgie::devices Threads::Threads)
lapsurgie_strict_warnings(lapsurgie-g1-bridge)
