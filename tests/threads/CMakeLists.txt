# The threaded code paths (issue 20): loops forced threaded on small scenes ([parallel] threading =
# "always"), 1 against 2 threads, invariants and resume on 2 threads; the main job at its real size.
debris_add_test(test_threaded_free_surface SOURCES test_threaded_free_surface.cpp LIBS debris_lbm TIMEOUT 120)
debris_add_test(test_threaded_runs SOURCES test_threaded_runs.cpp LIBS debris_io hdf5::hdf5 TIMEOUT 600)
target_include_directories(test_threaded_runs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reliability)
target_compile_definitions(test_threaded_runs PRIVATE SIMULATE_EXE="$<TARGET_FILE:simulate>"
                           SLOPE_IMPACT_EXE="$<TARGET_FILE:slope_impact>")
add_dependencies(test_threaded_runs simulate slope_impact)
