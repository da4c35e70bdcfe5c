# Frames of a running coupling::Simulation for the apps (simulate, slope_impact): particle
# snapshots (HDF5), OpenVDB frames (fluid grids + particle point grid), ParaView frames and the
# probes on their own clock (probe_log). It needs both coupling/
# and io/, which do not depend on each other, hence an app-side library.
add_library(debris_frame_export STATIC frame_export.cpp probe_log.cpp)
target_include_directories(debris_frame_export PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(debris_frame_export PUBLIC debris_coupling debris_io PRIVATE debris_flags)
