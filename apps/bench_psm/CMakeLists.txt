add_executable(bench_psm main.cpp)
target_link_libraries(bench_psm PRIVATE debris_coupling debris_flags)
