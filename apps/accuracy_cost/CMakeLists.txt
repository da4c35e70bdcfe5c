# accuracy_cost: what accuracy costs in wall time (issue 8). One source file per study; the
# table, the plot (plot_accuracy_cost.py through /usr/bin/python3) and the generated report.
add_executable(accuracy_cost
  main.cpp study_table.cpp run_meter.cpp report.cpp
  study_dam_break.cpp study_bingham.cpp study_drag.cpp study_dem_stiffness.cpp study_subcycling.cpp study_slope.cpp)
target_link_libraries(accuracy_cost PRIVATE debris_coupling debris_lbm debris_dem CLI11::CLI11 debris_flags)
target_compile_definitions(accuracy_cost PRIVATE DEBRIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           DEBRIS_SLOPE_IMPACT_EXE="$<TARGET_FILE:slope_impact>")
add_dependencies(accuracy_cost slope_impact)  # study 5 runs the slope_impact executable
