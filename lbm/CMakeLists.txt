# lbm/: the D3Q19 lattice Boltzmann fluid (DESIGN section 5). Knows nothing of particles.
# Sources are globbed (lbm/*.cpp and its subfolders, e.g. free_surface/, rheology/).
file(GLOB_RECURSE lbm_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(debris_lbm STATIC ${lbm_sources})
target_include_directories(debris_lbm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(debris_lbm PUBLIC OpenMP::OpenMP_CXX PRIVATE debris_flags)
