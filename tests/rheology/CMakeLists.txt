debris_add_test(test_rheology
  SOURCES test_smagorinsky.cpp
  LIBS debris_lbm)
