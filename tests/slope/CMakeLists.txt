# slope_impact end to end on the miniature scene (issue 7): conservation, load split, outputs.
debris_add_test(test_slope_impact SOURCES test_slope_impact.cpp LIBS debris_io TIMEOUT 900)
target_compile_definitions(test_slope_impact PRIVATE SLOPE_IMPACT_EXE="$<TARGET_FILE:slope_impact>")
add_dependencies(test_slope_impact slope_impact)
