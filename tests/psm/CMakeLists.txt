# PSM coupling, sub-cycling, per-cell density and fines (issue 6). test_psm runs in CTest (~minutes
# on 2 cores); test_psm_long (not registered) runs the finer resolutions documented in docs/psm.md.
debris_add_test(test_psm
  SOURCES test_psm_collide.cpp test_psm_float.cpp test_psm_second_moments.cpp test_overlap_momentum.cpp test_buoyancy.cpp test_free_surface_psm.cpp test_displacement.cpp test_drag.cpp test_settling.cpp test_fines.cpp test_scene_coupling.cpp test_coverage_snap.cpp
  LIBS debris_coupling TIMEOUT 600)
add_executable(test_psm_long test_drag.cpp test_settling.cpp)
target_link_libraries(test_psm_long PRIVATE debris_coupling GTest::gtest_main debris_flags)
target_compile_definitions(test_psm_long PRIVATE DEBRIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DEBRIS_PSM_LONG=1)
# The drag closure of unresolved spheres: packed-bed seepage against Ergun, settling (docs/psm.md, "unresolved spheres").
debris_add_test(test_psm_unresolved SOURCES test_unresolved_drag.cpp LIBS debris_coupling TIMEOUT 600)
