# libvtrender: pixels (frame scenes, PNG, plotting toolkit). Stands on libvtcore only (it reads
# frame files). Public headers in include/.
# libvtrender_movie: the movie encoder on libav (MP4, WebM, GIF), apart so that only the program
# that encodes movies (vtube-movie, cli/) loads libav's ~170 shared libraries: linked into vtube,
# they made every command take ~80 ms to start instead of ~10.
set(VT_RENDER_MOVIE_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/vt_render_movie.c
    ${CMAKE_CURRENT_SOURCE_DIR}/vt_render_encode.c
    ${CMAKE_CURRENT_SOURCE_DIR}/vt_render_gif.c
    ${CMAKE_CURRENT_SOURCE_DIR}/vt_render_pipeline.c)
file(GLOB VT_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
list(REMOVE_ITEM VT_RENDER_SOURCES ${VT_RENDER_MOVIE_SOURCES})
add_library(vtrender STATIC ${VT_RENDER_SOURCES})
target_include_directories(vtrender PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vtrender PUBLIC vtcore PkgConfig::CAIRO Threads::Threads m)
add_library(vtrender_movie STATIC ${VT_RENDER_MOVIE_SOURCES})
target_include_directories(vtrender_movie PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vtrender_movie PUBLIC vtrender PkgConfig::LIBAV)
