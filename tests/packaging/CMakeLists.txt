# The AppImage: its runtime on a small test image, and the console's AppImage
# built and run as a user would (packaging/appimage).
include(runtime.cmake)
include(appimage.cmake)
