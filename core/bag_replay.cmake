# core/tools: the replay of a recording through the current core (docs/recording.md "Replay").
target_sources(lapsurgie_core PRIVATE
  src/tools/bag_replay.cpp
  src/tools/bag_replay_compare.cpp
  src/tools/bag_replay_journal.cpp
)
