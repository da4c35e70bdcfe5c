add_executable(simulate main.cpp)
target_compile_definitions(simulate PRIVATE DEBRIS_APPS_DIR="${PROJECT_SOURCE_DIR}/apps")
target_link_libraries(simulate PRIVATE debris_frame_export debris_coupling debris_io CLI11::CLI11 debris_flags)
install(TARGETS simulate)
