# bench_coupled: the coupled slope step stage by stage at 1 and 2 threads, beside the free surface
# alone and the plain core, in one run (issue 22). Prints, asserts nothing.
add_executable(bench_coupled main.cpp)
target_compile_definitions(bench_coupled PRIVATE DEBRIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_coupled PRIVATE debris_coupling debris_io debris_flags)
