# Reliability (issue 9): checkpoint files (atomic, rotation, SIGKILL, file-size limit), exact resume
# through simulate, the overlap watchdog and its diagnostic checkpoint.
debris_add_test(test_checkpoint_file SOURCES test_checkpoint_file.cpp LIBS debris_io TIMEOUT 60)
debris_add_test(test_resume SOURCES test_resume.cpp LIBS debris_io hdf5::hdf5 TIMEOUT 180)
target_compile_definitions(test_resume PRIVATE SIMULATE_EXE="$<TARGET_FILE:simulate>")
add_dependencies(test_resume simulate)
debris_add_test(test_checkpoint_scene SOURCES test_checkpoint_scene.cpp LIBS debris_coupling TIMEOUT 30)
debris_add_test(test_overlap_watchdog SOURCES test_overlap_watchdog.cpp LIBS debris_coupling TIMEOUT 30)
debris_add_test(test_resume_coupled SOURCES test_resume_coupled.cpp LIBS debris_io hdf5::hdf5 TIMEOUT 300)
target_compile_definitions(test_resume_coupled PRIVATE SIMULATE_EXE="$<TARGET_FILE:simulate>")
add_dependencies(test_resume_coupled simulate)
debris_add_test(test_memory_estimate SOURCES test_memory_estimate.cpp LIBS debris_coupling TIMEOUT 60)
# Issue 20 item 3: every watchdog trips on a scene built to trip it; every unassemblable effect
# combination is refused with exit 2 and nothing written.
debris_add_test(test_watchdogs SOURCES test_watchdogs.cpp LIBS debris_coupling debris_io hdf5::hdf5 TIMEOUT 300)
target_compile_definitions(test_watchdogs PRIVATE SIMULATE_EXE="$<TARGET_FILE:simulate>")
add_dependencies(test_watchdogs simulate)
debris_add_test(test_refusals SOURCES test_refusals.cpp LIBS debris_io hdf5::hdf5 TIMEOUT 120)
target_compile_definitions(test_refusals PRIVATE SIMULATE_EXE="$<TARGET_FILE:simulate>")
add_dependencies(test_refusals simulate)
