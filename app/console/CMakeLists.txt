# lapsurgie-console: the surgeon console GUI (composition root of ui) and,
# with --headless, the teleoperation session alone.
add_executable(lapsurgie-console main.cpp headless.cpp)
target_link_libraries(lapsurgie-console PRIVATE lapsurgie::ui lapsurgie::devices)
lapsurgie_strict_warnings(lapsurgie-console)
