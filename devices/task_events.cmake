# devices/dds: the simulated task's events (docs/study.md "Task events on
# DDS"): the patient side's writer and the console's TaskEventSource.
target_sources(lapsurgie_devices PRIVATE
  src/dds/task_event_conversions.cpp
  src/dds/task_event_publisher.cpp
  src/dds/task_event_reader.cpp
)
