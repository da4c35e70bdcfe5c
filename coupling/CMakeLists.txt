# coupling/: scenes, the Simulation a scene assembles, PSM and fines (DESIGN sections 7, 8).
# Sources are globbed (coupling/*.cpp and subfolders).
file(GLOB_RECURSE coupling_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(debris_coupling STATIC ${coupling_sources})
target_include_directories(debris_coupling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(debris_coupling PUBLIC debris_lbm debris_dem PRIVATE tomlplusplus::tomlplusplus Eigen3::Eigen debris_flags)
