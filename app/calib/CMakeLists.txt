# lapsurgie-calib: intrinsics, RCM and registration from image folders (issue 7).
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgcodecs)
add_executable(lapsurgie-calib
  main.cpp
  arguments.cpp
  commands.cpp
  image_folder.cpp
  report.cpp
)
target_include_directories(lapsurgie-calib SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lapsurgie-calib PRIVATE lapsurgie::core opencv_core opencv_imgcodecs)
lapsurgie_strict_warnings(lapsurgie-calib)
