# review: a recording opened again (docs/recording.md "Review"): the review
# window and the console's Record / Open recording controls.
target_sources(lapsurgie_ui PRIVATE
  include/lapsurgie/ui/review/recording_actions.hpp
  include/lapsurgie/ui/review/recording_controller.hpp
  include/lapsurgie/ui/review/review_timeline.hpp
  include/lapsurgie/ui/review/review_window.hpp
  src/review/recording_controller.cpp
  src/review/review_chart.cpp
  src/review/review_chart.hpp
  src/review/review_export.cpp
  src/review/review_frame.cpp
  src/review/review_frame.hpp
  src/review/review_timeline.cpp
  src/review/review_window.cpp
)
