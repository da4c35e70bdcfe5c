# bench_dem: DEM particle-steps per second on the issue-5 scene (compare with in.bench_liggghts).
add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE debris_dem debris_flags)
