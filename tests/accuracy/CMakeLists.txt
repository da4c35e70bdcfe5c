# Quick mode of every accuracy_cost study (issue 8): the table is produced with the expected rows and
# the error falls with resolution where theory says it must. Runs the app (about 1-3 min in all).
debris_add_test(test_accuracy_cost SOURCES test_accuracy_quick.cpp TIMEOUT 400)
add_dependencies(test_accuracy_cost accuracy_cost)
target_compile_definitions(test_accuracy_cost PRIVATE ACCURACY_COST_EXE="$<TARGET_FILE:accuracy_cost>")
