# master_pad: files of this area of the ui (target_sources on lapsurgie_ui).
target_sources(lapsurgie_ui PRIVATE
  include/lapsurgie/ui/master_pad.hpp
  src/master_pad.cpp
  src/master_pad_canvas.hpp
  src/master_pad_canvas.cpp
)
