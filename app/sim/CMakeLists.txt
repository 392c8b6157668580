# lapsurgie-sim: the patient-side simulator (core/sim model, DDS patient side).
find_package(Threads REQUIRED)
add_executable(lapsurgie-sim
  main.cpp
  sim_options.cpp
  command_mailbox.cpp
  sim_loop.cpp
  sim_report.cpp
  task_event_relay.cpp
  shutdown_signal.cpp
  ../common/loop_thread.cpp
  sim_setup.cpp
  g1_sim.cpp
  g1_sim_loop.cpp
)
include(video.cmake)
target_link_libraries(lapsurgie-sim PRIVATE lapsurgie::devices Threads::Threads)
lapsurgie_strict_warnings(lapsurgie-sim)
