# DEM tests (issue 5): analytic and conservation references with stated tolerances.
debris_add_test(test_dem
  SOURCES test_materials.cpp test_contact_laws.cpp test_friction_rolling.cpp test_system.cpp test_breakage.cpp
  LIBS debris_dem TIMEOUT 120)
debris_add_test(test_dem_packing SOURCES test_packing.cpp test_packing_cache.cpp LIBS debris_dem TIMEOUT 300)
