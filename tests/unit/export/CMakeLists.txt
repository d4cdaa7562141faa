# Export layer: the design file written and read back (fdi-design/1).
file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TARGET fdi::export)
  fdi_add_test(export_tests SOURCES ${_src} LIBS fdi::export LABELS unit)
endif()
