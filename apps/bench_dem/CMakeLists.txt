# bench_dem: DEM particle-steps per second on the issue-5 scene, beside LIGGGHTS (in.bench_liggghts)
# when the liggghts binary is installed.
add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE debris_dem debris_flags)
target_compile_definitions(bench_dem PRIVATE DEBRIS_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
