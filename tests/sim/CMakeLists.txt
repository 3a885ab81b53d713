# Engine tests: the contact law by hand, engine invariants, the analytic validation, the CLI.
foreach(t test_contact test_engine test_kernels test_parts test_team test_fmt)
  add_executable(${t} ${t}.c)
  target_link_libraries(${t} PRIVATE vtsim)
  # white-box tests of the engine read its private state
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/sim)
  add_test(NAME sim_${t} COMMAND ${t})
endforeach()
set_tests_properties(sim_test_contact PROPERTIES LABELS "unit")
# The row formatter of series.csv against snprintf("%.10g") on millions of doubles.
set_tests_properties(sim_test_fmt PROPERTIES LABELS "unit")
set_tests_properties(sim_test_engine PROPERTIES LABELS "unit;physics")
# The AVX2 kernel against the scalar code, kernel by kernel; 77 = skipped (no AVX2 on this CPU,
# a failure instead with VT_REQUIRE_AVX2=1).
set_tests_properties(sim_test_kernels PROPERTIES LABELS "unit" SKIP_RETURN_CODE 77)
# A step in parts (threads, or in turn on one thread) against the whole step; 77 = no AVX2.
set_tests_properties(sim_test_parts PROPERTIES LABELS "unit" SKIP_RETURN_CODE 77)
# The choice between a team's threads and its parts in turn, fed with made-up step times.
set_tests_properties(sim_test_team PROPERTIES LABELS "unit")

# How far apart two cores are (a cache line there and back): built, not registered
# (scripts/bench.sh threads prints it before and after its timings).
add_executable(bench_pingpong bench_pingpong.c)
target_link_libraries(bench_pingpong PRIVATE Threads::Threads)

# scripts/prof_units.py (scripts/bench.sh profile) on hand-made profile tables.
add_test(NAME sim_prof_units COMMAND ${VT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_prof_units.py
                                     ${PROJECT_SOURCE_DIR})
set_tests_properties(sim_prof_units PROPERTIES LABELS "unit")

add_test(NAME sim_validate COMMAND vtube validate)
set_tests_properties(sim_validate PROPERTIES LABELS "physics")

add_test(NAME sim_cli_run COMMAND ${VT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_run.py $<TARGET_FILE:vtube>)
set_tests_properties(sim_cli_run PROPERTIES LABELS "cli")

add_test(NAME sim_determinism COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_determinism.sh $<TARGET_FILE:vtube>)
set_tests_properties(sim_determinism PROPERTIES LABELS "cli;physics")

add_test(NAME sim_threads COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_threads.sh $<TARGET_FILE:vtube>)
set_tests_properties(sim_threads PROPERTIES LABELS "cli;physics")

add_test(NAME sim_tall_pile COMMAND ${VT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_tall_pile.py $<TARGET_FILE:vtube>)
set_tests_properties(sim_tall_pile PROPERTIES LABELS "physics")

# The rigid ball (sim/vt_bounce.h): closed forms in C, an independent root find with scipy.
add_executable(test_bounce test_bounce.c)
target_link_libraries(test_bounce PRIVATE vtsim)
add_test(NAME sim_test_bounce COMMAND test_bounce)
add_test(NAME sim_bounce_scipy COMMAND ${VT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_bounce.py
                                       $<TARGET_FILE:test_bounce>)
set_tests_properties(sim_test_bounce sim_bounce_scipy PROPERTIES LABELS "unit;physics")

add_test(NAME sim_rest_energy COMMAND ${VT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_rest_energy.py $<TARGET_FILE:vtube>)
set_tests_properties(sim_rest_energy PROPERTIES LABELS "physics")

# checkpoints: kill and resume, extend, refused checkpoints (issue 11 §1)
add_test(NAME sim_resume COMMAND ${VT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_resume.py $<TARGET_FILE:vtube>
                                 ${CMAKE_CURRENT_BINARY_DIR}/resume_work)
set_tests_properties(sim_resume PROPERTIES LABELS "physics;cli" TIMEOUT 300)

# the force on the bottom plate against momentum (issue 9 §3)
add_test(NAME sim_plate_force COMMAND ${VT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plate_force.py
                                      $<TARGET_FILE:vtube> ${CMAKE_CURRENT_BINARY_DIR}/plate_force)
set_tests_properties(sim_plate_force PROPERTIES LABELS "physics" TIMEOUT 120)

# the tests that run threads, which CI also runs under ThreadSanitizer
set_property(TEST sim_threads sim_test_parts APPEND PROPERTY LABELS threads)
