file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
fdi_add_test(nullspace_tests SOURCES ${_src} LIBS fdi::nullspace LABELS unit)
