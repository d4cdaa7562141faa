# Reference tests: values from independent tools (Octave/SLICOT, SciPy, CSDP) and from the
# literature, with the scripts that produced them beside the data.
file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
fdi_add_test(reference_tests SOURCES ${_src}
  LIBS fdi::analysis fdi::model nlohmann_json::nlohmann_json LABELS reference)
