# Each area keeps its own tests; labels: unit, physics, cli, image, movie, slow (not run by default).
set(VT_TEST_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(VT_PYTHON /usr/bin/python3)
# tests/check.h, the check harness of every C test program
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(sweep)
add_subdirectory(render)
add_subdirectory(cli)
add_subdirectory(figures)
add_subdirectory(cluster)
add_subdirectory(fuzz)
add_subdirectory(python)
add_subdirectory(docs)
add_subdirectory(paper)

# Each library's prefix; core's modules sit under vt_ but never take an upper library's prefix.
add_test(NAME symbols_prefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh
                 "$<TARGET_FILE:vtcore>=^vt_(err|frames?|csv|fs|sections|le)_"
                 "$<TARGET_FILE:vtsim>=^vt_sim_"
                 "$<TARGET_FILE:vtanalysis>=^vt_an_"
                 "$<TARGET_FILE:vtsweep>=^vt_sweep_"
                 "$<TARGET_FILE:vtrender>=^vt_render_"
                 "$<TARGET_FILE:vtrender_movie>=^vt_render_"
                 "$<TARGET_FILE:vtexport>=^vt_export_"
                 "$<TARGET_FILE:vtfig>=^vt_fig_")
set_tests_properties(symbols_prefix PROPERTIES LABELS "unit")
