# Benchmarks: not tests. `bench_kinematics` (Google Benchmark) times the
# instrument model; `compare_scipy.py` runs the paper's SciPy solver on the
# same targets as lapsurgie-kin and prints both medians and their ratio.
find_package(benchmark REQUIRED)

add_executable(bench_kinematics bench_kinematics.cpp)
target_link_libraries(bench_kinematics PRIVATE lapsurgie::core benchmark::benchmark)
lapsurgie_strict_warnings(bench_kinematics)

add_executable(bench_teleop bench_teleop.cpp)
target_link_libraries(bench_teleop PRIVATE lapsurgie::core)
lapsurgie_strict_warnings(bench_teleop)

# The G1 arm IK per solve along smooth 500 Hz trajectories, and
# `compare_g1_ik.py`: lapsurgie-kin g1 ik against SciPy on xr_teleoperate's cost.
add_executable(bench_g1_ik bench_g1_ik.cpp)
target_link_libraries(bench_g1_ik PRIVATE lapsurgie::core)
lapsurgie_strict_warnings(bench_g1_ik)

find_program(LAPSURGIE_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_custom_target(bench-compare
  COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/compare_scipy.py
          --kin $<TARGET_FILE:lapsurgie-kin>
          --profile ${LAPSURGIE_DEFAULT_PROFILE}
  DEPENDS lapsurgie-kin
  USES_TERMINAL
  COMMENT "C++ inverse map vs the paper's SciPy TRF on the same targets")

# The live θ plots' cost on the GUI thread (a shown PlotsPanel, 1 kHz
# telemetry, 30 Hz pump): `bench_gui_plots [seconds]`, offscreen by default.
add_executable(bench_gui_plots bench_gui_plots.cpp)
target_link_libraries(bench_gui_plots PRIVATE lapsurgie::ui)
lapsurgie_strict_warnings(bench_gui_plots)

# The video benchmark's replay sender (issue 6): encode a timestamp-striped
# H.264 file once, then send it over RTP at real time (bench/video_latency.py).
add_executable(bench_video_replay bench_video_replay.cpp)
target_link_libraries(bench_video_replay PRIVATE lapsurgie::devices)
lapsurgie_strict_warnings(bench_video_replay)

# DDS-Security's cost on the master → servo_cp path, plain and secured side
# by side in one run (docs/security.md): `bench_secure_link [--seconds S]`.
add_executable(bench_secure_link bench_secure_link.cpp)
target_include_directories(bench_secure_link PRIVATE ${PROJECT_SOURCE_DIR}/devices/src)
target_link_libraries(bench_secure_link PRIVATE lapsurgie::devices lapsurgie_dds_types fastrtps fastcdr)
lapsurgie_strict_warnings(bench_secure_link)

# The session recorder's writer thread at 1 kHz telemetry and master inputs
# (docs/recording.md): `bench_recorder [--seconds S]`, JSON of its CPU share.
add_executable(bench_recorder recorder_bench.cpp)
target_link_libraries(bench_recorder PRIVATE lapsurgie::devices)
lapsurgie_strict_warnings(bench_recorder)
