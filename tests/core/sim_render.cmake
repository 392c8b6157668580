# tests/core: the simulated stereo endoscope (issue 6).
target_sources(lapsurgie_core_tests PRIVATE
  sim_render_camera_test.cpp
  sim_render_renderer_test.cpp
)
