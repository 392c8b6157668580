# plots: files of this area of the ui (target_sources on lapsurgie_ui).
# The live θ1/θ2 plots: PlotWindow (decimated sliding window, no Qt),
# ArmChart (one arm's Qt chart, with its hand-drawn labels and hover read-out)
# and the PlotsPanel that holds both.
target_sources(lapsurgie_ui PRIVATE
  include/lapsurgie/ui/plots_panel.hpp
  src/plots_panel.cpp
  src/plot_arm_chart.hpp
  src/plot_style.hpp
  src/plot_arm_chart.cpp
  src/plot_hover.hpp
  src/plot_hover.cpp
  src/plot_labels.hpp
  src/plot_labels.cpp
  src/plot_window.hpp
  src/plot_window.cpp
)
