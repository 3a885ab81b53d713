# vtube: argument parsing, progress, exit codes. No physics here.
# vtube-movie: `vtube movie`, a program of its own so that only it is linked with libav (vtube
# runs it, helper_exec.c): libav's ~170 shared libraries made every vtube command take ~80 ms to
# start.
include(GNUInstallDirs)
set(VT_CLI_SHARED cli_util.c cli_frames.c picture_options.c)
add_library(vtcli OBJECT ${VT_CLI_SHARED})
target_link_libraries(vtcli PUBLIC vtsim vtrender)
file(GLOB VT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
list(REMOVE_ITEM VT_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cmd_movie.c
     ${CMAKE_CURRENT_SOURCE_DIR}/movie_main.c)
foreach(f ${VT_CLI_SHARED})
  list(REMOVE_ITEM VT_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${f})
endforeach()
add_executable(vtube ${VT_CLI_SOURCES} $<TARGET_OBJECTS:vtcli>)
target_link_libraries(vtube PRIVATE vtsim vtanalysis vtsweep vtrender vtexport vtfig Threads::Threads)
add_executable(vtube-movie movie_main.c cmd_movie.c $<TARGET_OBJECTS:vtcli>)
target_link_libraries(vtube-movie PRIVATE vtrender_movie vtsim Threads::Threads)
# vtube finds vtube-movie next to itself (the build tree) or in the installed helper folder,
# given relative to the installed vtube's folder.
file(RELATIVE_PATH VT_HELPER_REL ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBEXECDIR}/vtube)
set_source_files_properties(helper_exec.c PROPERTIES COMPILE_DEFINITIONS VT_HELPER_DIR="${VT_HELPER_REL}")
add_dependencies(vtube vtube-movie)
# `cmake --install build --prefix ~/.local` puts vtube in ~/.local/bin and vtube-movie in
# ~/.local/libexec/vtube (README, "Getting vtube on your PATH").
install(TARGETS vtube RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS vtube-movie RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/vtube)
