# study: the console's Study menu (docs/study.md): the study database session,
# the trial panel, the questionnaire, the statistics window with its charts
# (PNG and SVG export: Qt6::Svg's QSvgGenerator).
find_package(Qt6 6.4 REQUIRED COMPONENTS Svg)
target_sources(lapsurgie_ui PRIVATE
  include/lapsurgie/ui/study/questionnaire_dialog.hpp
  include/lapsurgie/ui/study/statistics_window.hpp
  include/lapsurgie/ui/study/study_charts.hpp
  include/lapsurgie/ui/study/study_controller.hpp
  include/lapsurgie/ui/study/study_session.hpp
  include/lapsurgie/ui/study/trial_panel.hpp
  src/study/questionnaire_dialog.cpp
  src/study/statistics_window.cpp
  src/study/study_charts.cpp
  src/study/study_controller.cpp
  src/study/study_session.cpp
  src/study/study_tables.cpp
  src/study/study_tables.hpp
  src/study/trial_panel.cpp
  src/study/trial_panel_entry.cpp
)
target_link_libraries(lapsurgie_ui PRIVATE Qt6::Svg)
