# tests/core: lapsurgie/common: the lock-free latest-value slot (the
# console's loop thread hands its commands to the publisher thread through
# it) and the fixed-capacity text of events and results.
target_sources(lapsurgie_core_tests PRIVATE
  latest_slot_test.cpp
  bounded_text_test.cpp
)
