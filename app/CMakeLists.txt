# app: executables and their composition roots.
add_executable(lapsurgie-kin kin/main.cpp)
target_link_libraries(lapsurgie-kin PRIVATE lapsurgie::core)
lapsurgie_strict_warnings(lapsurgie-kin)

add_executable(lapsurgie-replay replay/main.cpp replay/bag_input.cpp)
target_link_libraries(lapsurgie-replay PRIVATE lapsurgie::core lapsurgie::devices)
lapsurgie_strict_warnings(lapsurgie-replay)

add_subdirectory(sim)
add_subdirectory(g1_bridge)
add_subdirectory(calib)
add_subdirectory(console)
add_subdirectory(pki)
add_subdirectory(study)
