# core/sim: the peg-transfer task in the simulator (docs/study.md): rings
# that can be grasped, straws, and the paper's error rules.
target_sources(lapsurgie_core PRIVATE
  src/sim/task_events.cpp
  src/sim/peg_transfer_geometry.cpp
  src/sim/peg_transfer_task.cpp
  src/sim/peg_transfer_rules.cpp
)
