add_executable(slope_impact main.cpp case_run.cpp case_summary.cpp ensemble.cpp)
target_compile_definitions(slope_impact PRIVATE DEBRIS_APPS_DIR="${PROJECT_SOURCE_DIR}/apps" DEBRIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(slope_impact PRIVATE debris_frame_export debris_coupling debris_io CLI11::CLI11 debris_flags)
install(TARGETS slope_impact)
