# Each area keeps its own tests; labels: unit, physics, cli, image, movie, slow (not run by default).
set(VT_TEST_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(VT_PYTHON /usr/bin/python3)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(render)
add_subdirectory(cli)
