debris_add_test(test_rheology
  SOURCES test_smagorinsky.cpp test_tau_solve.cpp test_poiseuille.cpp
  LIBS debris_lbm)
