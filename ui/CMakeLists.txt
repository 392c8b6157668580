# ui: Qt Widgets front end (windows, panels, plots, dialogs). Depends on
# devices and, through it, core; nothing below ui may include Qt. It only
# presents and forwards: the session (devices) runs the loop.
find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets Charts)

add_library(lapsurgie_ui STATIC
  include/lapsurgie/ui/about_dialog.hpp
  include/lapsurgie/ui/console_panels.hpp
  include/lapsurgie/ui/guarded_call.hpp
  include/lapsurgie/ui/instrument_panel.hpp
  include/lapsurgie/ui/instrument_panel_controller.hpp
  include/lapsurgie/ui/inverse_result_view.hpp
  include/lapsurgie/ui/layout_audit.hpp
  include/lapsurgie/ui/main_window.hpp
  include/lapsurgie/ui/preferences.hpp
  include/lapsurgie/ui/profile_summary_view.hpp
  include/lapsurgie/ui/session_pump.hpp
  include/lapsurgie/ui/tip_target_editor.hpp
  src/about_dialog.cpp
  src/console_panels.cpp
  src/guarded_call.cpp
  src/guarded_control.cpp
  src/guarded_control.hpp
  src/display_format.hpp
  src/instrument_panel.cpp
  src/instrument_panel_controller.cpp
  src/inverse_result_view.cpp
  src/layout_audit.cpp
  src/main_window.cpp
  src/main_window_layout.cpp
  src/preferences.cpp
  src/profile_summary_view.cpp
  src/session_pump.cpp
  src/tip_target_editor.cpp
)
# Each area lists its own files (one owner per fragment).
include(panels.cmake)
include(plots.cmake)
include(settings.cmake)
include(master_pad.cmake)
include(video.cmake)
include(calibration.cmake)
include(robot.cmake)
include(study.cmake)
include(review.cmake)

add_library(lapsurgie::ui ALIAS lapsurgie_ui)
# moc runs for this target only; core and devices stay free of Qt tooling.
set_target_properties(lapsurgie_ui PROPERTIES AUTOMOC ON)
target_include_directories(lapsurgie_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(lapsurgie_ui PUBLIC lapsurgie::devices Qt6::Widgets Qt6::Charts)
lapsurgie_strict_warnings(lapsurgie_ui)
