cmake_minimum_required(VERSION 3.22)
project(debris_engine VERSION 0.1 LANGUAGES C CXX)

# Debris-flow impact engine: D3Q19 LBM free surface + Herschel-Bulkley + DEM via PSM.
# Libraries and their one-way dependencies (DESIGN section 2):
#   apps -> coupling -> lbm, dem ;  apps -> io -> lbm, dem ;  tests -> any.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(DEBRIS_NATIVE "Compile for this machine's CPU (-march=native); the build runs where it is built" ON)
option(DEBRIS_BUILD_TESTS "Build the GoogleTest suite" ON)

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

# Flags for the project's own code only (dependencies come in as system headers).
add_library(debris_flags INTERFACE)
# -fno-math-errno: sqrt/pow without the errno path, so the cell loops vectorise (errno is never read)
target_compile_options(debris_flags INTERFACE -Wall -Wextra -fno-math-errno $<$<BOOL:${DEBRIS_NATIVE}>:-march=native>)
target_link_libraries(debris_flags INTERFACE OpenMP::OpenMP_CXX)

add_subdirectory(lbm)
add_subdirectory(dem)
add_subdirectory(io)
add_subdirectory(coupling)
add_subdirectory(apps)
if(DEBRIS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
