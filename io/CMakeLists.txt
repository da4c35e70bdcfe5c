# io/: HDF5 time series and checkpoints, OpenVDB frames (DESIGN section 9). No physics.
# HDF5 and OpenVDB stay behind this library's own plain headers (OpenVDB headers are slow to compile).
file(GLOB_RECURSE io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(debris_io STATIC ${io_sources})
target_include_directories(debris_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(debris_io PUBLIC debris_lbm PRIVATE hdf5::hdf5 hdf5::hdf5_cpp OpenVDB::openvdb debris_flags)
