# lapsurgie-console: the surgeon console GUI (composition root of ui).
add_executable(lapsurgie-console main.cpp)
target_link_libraries(lapsurgie-console PRIVATE lapsurgie::ui)
lapsurgie_strict_warnings(lapsurgie-console)
