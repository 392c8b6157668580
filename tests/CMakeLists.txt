# Tests mirror the code: core/ (GoogleTest, label unit), ui/ (Qt Test, label
# gui, offscreen), integration/ (whole tools against independent references).
add_subdirectory(core)
add_subdirectory(layering)
if(NOT LAPSURGIE_CORE_ONLY)
  add_subdirectory(ui)
  add_subdirectory(integration)
endif()
