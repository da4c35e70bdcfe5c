# lbm/: the D3Q19 lattice Boltzmann fluid (DESIGN section 5). Knows nothing of particles.
add_library(debris_lbm STATIC
  geometry.cpp
  bounce_back.cpp
  fluid_solver.cpp
  units.cpp
)
target_include_directories(debris_lbm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(debris_lbm PUBLIC OpenMP::OpenMP_CXX PRIVATE debris_flags)
