# tests/core: the instrument kinematics (the warm-started
# soft-limit solve against the cold two-basin one).
target_sources(lapsurgie_core_tests PRIVATE
  inverse_map_warm_start_test.cpp
)
