# plots: GUI tests of this area (target_sources on lapsurgie_gui_tests, lapsurgie_gui_test(...)).
target_sources(lapsurgie_gui_tests PRIVATE test_plots.cpp plot_test_rig.hpp plot_chart_probe.hpp plot_chart_probe.cpp)
lapsurgie_gui_test(NAME gui.plots CLASS PlotsTest)
