# Tests of the frame file, the XYZ export, the renderer, the movie encoder and imgdiff.
# Labels: unit, cli, image, movie.

add_executable(test_frames test_frames.c)
target_link_libraries(test_frames PRIVATE vtsim m)
add_test(NAME render.frames COMMAND test_frames ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(render.frames PROPERTIES LABELS "unit")
