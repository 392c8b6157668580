# study: the console's study mode (trial panel, questionnaire, statistics
# window and its exports) on a real study database (docs/study.md).
target_sources(lapsurgie_gui_tests PRIVATE test_study.cpp test_study_dds.cpp)
lapsurgie_gui_test(NAME gui.study CLASS StudyTest)
# The same panel fed by the real DDS reader (private loopback domain 219).
lapsurgie_gui_test(NAME gui.study_dds CLASS StudyDdsTest LABELS integration)
