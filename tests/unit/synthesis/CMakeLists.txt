file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
fdi_add_test(synthesis_tests SOURCES ${_src} LIBS fdi::synthesis LABELS unit)
target_compile_definitions(synthesis_tests PRIVATE FDI_SYNTHESIS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
