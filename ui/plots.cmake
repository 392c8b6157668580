# plots: files of this area of the ui (target_sources on lapsurgie_ui).
# The live θ1/θ2 plots: PlotWindow (decimated sliding window, no Qt),
# ArmChart (one arm's Qt chart) and the PlotsPanel that holds both.
target_sources(lapsurgie_ui PRIVATE
  include/lapsurgie/ui/plots_panel.hpp
  src/plots_panel.cpp
  src/plot_arm_chart.hpp
  src/plot_arm_chart.cpp
  src/plot_window.hpp
  src/plot_window.cpp
)
