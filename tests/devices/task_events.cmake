# tests/devices: the simulated task's events over DDS (docs/study.md "Task
# events on DDS"), domains 150 + 74 … 78.
target_sources(lapsurgie_devices_tests PRIVATE task_event_test.cpp)
