debris_add_test(test_rheology
  SOURCES test_smagorinsky.cpp test_tau_solve.cpp test_poiseuille.cpp test_hard_cases.cpp test_yield_stress_dam_break.cpp
          test_yield_stress_layer.cpp test_hard_cases_free_surface.cpp
  LIBS debris_lbm)
# The scene keys need the coupling library (scene reader); kept in their own executable so the
# physics tests above build with debris_lbm alone.
debris_add_test(test_scene_rheology
  SOURCES test_scene_rheology.cpp
  LIBS debris_coupling)
