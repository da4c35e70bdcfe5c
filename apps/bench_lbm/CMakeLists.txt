add_executable(bench_lbm main.cpp)
target_link_libraries(bench_lbm PRIVATE debris_lbm debris_flags)
