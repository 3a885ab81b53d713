# libvtsim: the engine and its file formats. Every .c here belongs to it.
file(GLOB VT_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(vtsim STATIC ${VT_SIM_SOURCES})
target_include_directories(vtsim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vtsim PUBLIC GSL::gsl PkgConfig::JANSSON ZLIB::ZLIB m)
