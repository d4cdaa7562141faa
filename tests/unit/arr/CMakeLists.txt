file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
fdi_add_test(arr_tests SOURCES ${_src} LIBS fdi::arr LABELS unit)
target_compile_definitions(arr_tests PRIVATE FDI_ARR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
