# panels: the operator panels (arms, link, events, controls) and the keyboard pedals.
target_sources(lapsurgie_ui PRIVATE
  include/lapsurgie/ui/arms_panel.hpp
  include/lapsurgie/ui/controls_panel.hpp
  include/lapsurgie/ui/events_panel.hpp
  include/lapsurgie/ui/keyboard_pedals.hpp
  include/lapsurgie/ui/link_panel.hpp
  src/arm_column.cpp
  src/arm_display.cpp
  src/arms_panel.cpp
  src/controls_panel.cpp
  src/events_panel.cpp
  src/keyboard_pedals.cpp
  src/link_figures.cpp
  src/link_panel.cpp
)
