# libvtsim: the engine (parameters, contact law, integrator, neighbour list, protocol, run.json,
# validation experiments). Public headers in include/; vt_engine.h is the engine's private state.
file(GLOB VT_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(vtsim STATIC ${VT_SIM_SOURCES})
target_include_directories(vtsim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vtsim PUBLIC vtcore GSL::gsl PkgConfig::JANSSON Threads::Threads m)
# The AVX2 build of the per-disk passes (used only when the CPU has AVX2; no FMA).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64|i.86)$")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/vt_integrate_avx2.c PROPERTIES COMPILE_OPTIONS -mavx2)
  # The baseline build of the same passes: GCC notes that 32-byte vectors are passed differently
  # since GCC 4.6; the helpers are always inlined, so no such call exists.
  if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/vt_integrate.c PROPERTIES COMPILE_OPTIONS -Wno-psabi)
  endif()
endif()
