# tests/ui/video: the HMD window, the preview and the feed (offscreen, raster
# view), and the OpenGL view on Mesa under Xvfb.
target_sources(lapsurgie_gui_tests PRIVATE
  hud_layout_checks.hpp
  test_video_frames.hpp
  test_video_gl.cpp
  test_video_hmd.cpp
  test_video_preview.cpp
)
lapsurgie_gui_test(NAME gui.video_hmd CLASS HmdWindowTest)
lapsurgie_gui_test(NAME gui.video_preview CLASS VideoPreviewTest)

# The GL view needs a real GL context: Mesa's llvmpipe on a private Xvfb
# display (xvfb-run -a picks a free one); packaging/setup-debian.sh installs it.
find_program(LAPSURGIE_XVFB_RUN xvfb-run REQUIRED)
add_test(NAME gui.video_gl
         COMMAND ${LAPSURGIE_XVFB_RUN} -a -s "-screen 0 1920x1080x24"
                 $<TARGET_FILE:lapsurgie_gui_tests> VideoGlTest)
set_tests_properties(gui.video_gl PROPERTIES
  LABELS "gui"
  ENVIRONMENT "QT_QPA_PLATFORM=xcb;LAPSURGIE_REQUIRE_GL=1;LAPSURGIE_TEST_ARTIFACTS=${LAPSURGIE_GUI_ARTIFACTS}"
  TIMEOUT 120)
