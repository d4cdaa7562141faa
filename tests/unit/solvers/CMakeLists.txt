file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
fdi_add_test(solvers_tests SOURCES ${_src} LIBS fdi::solvers LABELS unit)
target_compile_definitions(solvers_tests PRIVATE FDI_SOLVERS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
