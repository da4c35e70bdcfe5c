debris_add_test(test_scene SOURCES test_scene_errors.cpp test_scene_load.cpp test_scene_fuzz.cpp test_placed_spheres.cpp LIBS debris_coupling)
debris_add_test(test_simulate_app SOURCES test_simulate_app.cpp LIBS debris_coupling debris_io)
target_compile_definitions(test_simulate_app PRIVATE SIMULATE_EXE="$<TARGET_FILE:simulate>")
add_dependencies(test_simulate_app simulate)
