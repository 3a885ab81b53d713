# Tests of the frame file, the XYZ export, the renderer, the movie encoder and imgdiff.
# Labels: unit, cli, image, movie.

add_executable(test_frames test_frames.c)
target_link_libraries(test_frames PRIVATE vtsim m)
add_test(NAME render.frames COMMAND test_frames ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(render.frames PROPERTIES LABELS "unit")

# synthetic runs (analytic trajectories, no simulation) for movie tests and the benchmark
add_library(vt_test_synth STATIC synth.c)
target_include_directories(vt_test_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vt_test_synth PUBLIC vtsim m)
add_executable(vt_synth_frames synth_frames.c)
target_link_libraries(vt_synth_frames PRIVATE vt_test_synth)
