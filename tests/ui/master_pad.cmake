# master_pad: GUI tests of this area (target_sources on lapsurgie_gui_tests, lapsurgie_gui_test(...)).
target_sources(lapsurgie_gui_tests PRIVATE test_master_pad.cpp)
lapsurgie_gui_test(NAME gui.master_pad CLASS MasterPadTest)
