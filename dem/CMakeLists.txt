# dem/: spheres, contact laws, walls, breakage, packing (DESIGN section 6). Knows nothing of the lattice.
add_library(debris_dem STATIC
  material.cpp
  particles.cpp
  walls.cpp
  neighbor_list.cpp
  timestep.cpp
  breakage.cpp
  dem_system.cpp
  packing.cpp
  packing_cache.cpp
  wall_load.cpp
)
target_include_directories(debris_dem PUBLIC ${PROJECT_SOURCE_DIR})
# debris_flags carries -Wall -Wextra -march=native and OpenMP; OpenMP is needed by users too
# (the headers do not use it, but the static library's objects do).
target_link_libraries(debris_dem PRIVATE debris_flags tomlplusplus::tomlplusplus PUBLIC OpenMP::OpenMP_CXX)
# The contact sums give the same bits on any number of threads only if a reaction rounds alike in
# each branch that adds it (direct, spilled, replayed: dem_system.cpp, compute_forces_impl); with
# contraction the compiler fused -f_ij differently in two branches (one ulp apart).
set_source_files_properties(dem_system.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
