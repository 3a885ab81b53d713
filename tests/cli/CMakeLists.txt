# Tests of the plotting toolkit, `vtube sweep` and `vtube figure` (labels: unit, cli, image).
add_executable(vt_plot_unit plot_unit.c)
target_link_libraries(vt_plot_unit PRIVATE vtrender)
add_test(NAME plot_ticks_font COMMAND vt_plot_unit)
set_tests_properties(plot_ticks_font PROPERTIES LABELS "unit")
