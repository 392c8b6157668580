# tests/core: the simulated peg-transfer task on scripted ring motions.
target_sources(lapsurgie_core_tests PRIVATE
  sim_task_test.cpp
  sim_task_scene_test.cpp
)
