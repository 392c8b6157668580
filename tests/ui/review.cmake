# review: the review window on a fixture recording and the console's Record
# controls (docs/recording.md "Review").
target_sources(lapsurgie_gui_tests PRIVATE test_review.cpp)
lapsurgie_gui_test(NAME gui.review CLASS ReviewTest)
