# Tests mirror the code: core/ (GoogleTest, label unit), ui/ (Qt Test, label
# gui, offscreen), devices/ (real Fast DDS on loopback, label integration),
# interop/ (a CycloneDDS peer), integration/ (whole programs together).
add_subdirectory(core)
add_subdirectory(layering)
if(NOT LAPSURGIE_CORE_ONLY)
  add_subdirectory(devices)
  add_subdirectory(interop)
  add_subdirectory(ui)
  add_subdirectory(integration)
  add_subdirectory(packaging)
  add_subdirectory(netfault)
endif()
