# tests/core: the replay of a recording through the current core (docs/recording.md "Replay").
target_sources(lapsurgie_core_tests PRIVATE
  bag_replay_test.cpp
  bag_replay_journal_test.cpp
)
