file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
fdi_add_test(core_tests SOURCES ${_src} LIBS fdi::core LABELS unit)
