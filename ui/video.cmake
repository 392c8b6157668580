# ui/video: the video feed (thread adapter), the stereo views (OpenGL with
# YUV→RGB on the GPU in a native child window, raster fallback), the HUD,
# the HMD window and the preview.
find_package(Qt6 6.4 REQUIRED COMPONENTS OpenGL)
target_sources(lapsurgie_ui PRIVATE
  include/lapsurgie/ui/video/hmd_window.hpp
  include/lapsurgie/ui/video/hud.hpp
  include/lapsurgie/ui/video/stereo_view.hpp
  include/lapsurgie/ui/video/video_feed.hpp
  include/lapsurgie/ui/video/video_preview.hpp
  include/lapsurgie/ui/video/video_panels.hpp
  src/video/gl_stereo_surface.cpp
  src/video/gl_stereo_window.cpp
  src/video/gl_stereo_window.hpp
  src/video/gl_video_renderer.cpp
  src/video/gl_video_renderer.hpp
  src/video/hmd_window.cpp
  src/video/hud_painter.cpp
  src/video/raster_stereo_surface.cpp
  src/video/stereo_surfaces.hpp
  src/video/stereo_view.cpp
  src/video/video_feed.cpp
  src/video/video_preview.cpp
  src/video/video_panels.cpp
)
target_link_libraries(lapsurgie_ui PUBLIC Qt6::OpenGL)
