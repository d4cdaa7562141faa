file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
fdi_add_test(structure_tests SOURCES ${_src} LIBS fdi::structure fdi::analysis LABELS unit)
# toml_reader_test.cpp tests the layer's internal TOML reader.
target_include_directories(structure_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/src/structure)
