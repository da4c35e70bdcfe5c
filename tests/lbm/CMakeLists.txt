debris_add_test(test_lbm_core
  SOURCES test_lattice.cpp test_channel_flows.cpp test_taylor_green.cpp test_hydrostatic.cpp test_units.cpp
  LIBS debris_lbm)
