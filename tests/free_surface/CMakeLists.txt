debris_add_test(test_free_surface
  SOURCES test_invariants.cpp test_rest.cpp test_dam_break.cpp test_vdb_frames.cpp test_scene.cpp test_register_path.cpp test_wall_momentum.cpp
  LIBS debris_lbm debris_io debris_coupling
  TIMEOUT 400)
# Per-cell fluid density (DESIGN 5.6): the bed load of heavier and stratified columns at rest.
debris_add_test(test_free_surface_density SOURCES test_density_load.cpp LIBS debris_lbm debris_coupling TIMEOUT 120)
# Constitutive laws on the free surface through the Simulation assembly (issue 21).
debris_add_test(test_free_surface_rheology_scene SOURCES test_scene_rheology_run.cpp LIBS debris_lbm debris_coupling TIMEOUT 300)
# A laminar film down an incline against Nusselt's solution (issue 23, item 4).
debris_add_test(test_free_surface_film SOURCES test_film.cpp LIBS debris_lbm TIMEOUT 300)
