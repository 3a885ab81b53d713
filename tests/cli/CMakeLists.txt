# Tests of `vtube sweep` and `vtube figure` (labels: cli, image); the plotting toolkit's own
# tests are in tests/render.
foreach(case list resume errors bytes single spacetime rt_short spacetime_hostile regime
             bifurcation sensitivity)
  add_test(NAME figure_${case}
           COMMAND ${VT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_figures.py $<TARGET_FILE:vtube> ${case})
  set_tests_properties(figure_${case} PROPERTIES LABELS "cli" TIMEOUT 120)
endforeach()
# fig1 from a short sweep against the committed reference (regenerate: test_figures.py VTUBE
# image tests/reference --regenerate, then look at it).
add_test(NAME figure_image_fig1
         COMMAND ${VT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_figures.py $<TARGET_FILE:vtube> image
                 ${VT_TEST_SOURCE_DIR}/reference)
set_tests_properties(figure_image_fig1 PROPERTIES LABELS "image" TIMEOUT 120)
# Under -DVT_SANITIZE, LeakSanitizer would report fontconfig's process-lifetime caches.
set_tests_properties(figure_list figure_resume figure_errors figure_bytes
                     figure_single figure_spacetime figure_rt_short figure_spacetime_hostile
                     figure_regime figure_bifurcation figure_sensitivity figure_image_fig1
                     PROPERTIES
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
# `vtube movie` through the helper vtube-movie, installed and in the build tree.
add_test(NAME cli.movie_helper
         COMMAND ${VT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_helper.py ${CMAKE_COMMAND}
                 ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/helper_work)
set_tests_properties(cli.movie_helper PROPERTIES LABELS "cli;movie" TIMEOUT 120)
if(VT_SANITIZE)
  set_property(TEST cli.movie_helper APPEND PROPERTY ENVIRONMENT
               "LSAN_OPTIONS=suppressions=${VT_TEST_SOURCE_DIR}/render/lsan.supp")
endif()
