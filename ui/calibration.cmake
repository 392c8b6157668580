# ui/calibration: the three calibration wizards (intrinsics, RCM,
# registration), their frame seam and the worker thread that runs the core
# sessions off the GUI thread.
target_sources(lapsurgie_ui PRIVATE
  include/lapsurgie/ui/calibration/calibration_frame.hpp
  include/lapsurgie/ui/calibration/calibration_image_view.hpp
  include/lapsurgie/ui/calibration/calibration_pages.hpp
  include/lapsurgie/ui/calibration/calibration_wizard.hpp
  include/lapsurgie/ui/calibration/calibration_worker.hpp
  include/lapsurgie/ui/calibration/intrinsics_wizard.hpp
  include/lapsurgie/ui/calibration/rcm_wizard.hpp
  include/lapsurgie/ui/calibration/registration_wizard.hpp
  include/lapsurgie/ui/calibration/video_feed_frame_source.hpp
  src/calibration/calibration_frame.cpp
  src/calibration/calibration_image_view.cpp
  src/calibration/calibration_pages.cpp
  src/calibration/calibration_wizard.cpp
  src/calibration/calibration_worker.cpp
  src/calibration/capture_page.cpp
  src/calibration/intrinsics_wizard.cpp
  src/calibration/overlay_painting.cpp
  src/calibration/overlay_painting.hpp
  src/calibration/registration_wizard.cpp
  src/calibration/rcm_wizard.cpp
  src/calibration/review_format.hpp
  src/calibration/session_adapters.cpp
  src/calibration/session_adapters.hpp
  src/calibration/video_feed_frame_source.cpp
)
