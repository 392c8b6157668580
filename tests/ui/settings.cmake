# settings: GUI tests of this area (target_sources on lapsurgie_gui_tests, lapsurgie_gui_test(...)).
target_sources(lapsurgie_gui_tests PRIVATE test_settings_dialog.cpp)
lapsurgie_gui_test(NAME gui.settings_dialog CLASS SettingsDialogTest)
target_sources(lapsurgie_gui_tests PRIVATE test_preferences.cpp)
lapsurgie_gui_test(NAME gui.preferences CLASS PreferencesTest)
