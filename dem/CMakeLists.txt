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
