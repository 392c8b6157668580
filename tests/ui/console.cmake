# console: the whole window on a real session (real loop, real Fast DDS on
# loopback, a patient side in the test process).
target_sources(lapsurgie_gui_tests PRIVATE console_rig.hpp console_rig.cpp test_console_window.cpp)
lapsurgie_gui_test(NAME gui.console_window CLASS ConsoleWindowTest LABELS integration)
# The window's video (preview, HMD window, HUD) with a real test-pattern source.
target_sources(lapsurgie_gui_tests PRIVATE test_console_video.cpp)
lapsurgie_gui_test(NAME gui.console_video CLASS ConsoleVideoTest)
# What reaches the loop on the operator's behalf: keyboard pedals by the
# configuration's "pedals", their heartbeat, the exception boundary.
target_sources(lapsurgie_gui_tests PRIVATE test_operator_inputs.cpp)
lapsurgie_gui_test(NAME gui.operator_inputs CLASS OperatorInputsTest LABELS integration)
# The window as a person sees it on the cart's 1920×1080 screen and a 1366×768
# laptop: nothing cut off, squeezed or off screen; View ▸ Reset layout.
target_sources(lapsurgie_gui_tests PRIVATE test_window_fit.cpp)
lapsurgie_gui_test(NAME gui.window_fit CLASS WindowFitTest SCREENS screens-cart.json)
