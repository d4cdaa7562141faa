# The fdi command-line tool: one source file per subcommand.
file(GLOB FDI_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(FDI_CLI_SOURCES)
  add_executable(fdi ${FDI_CLI_SOURCES})
  target_link_libraries(fdi PRIVATE fdi::analysis fdi::model CLI11::CLI11 nlohmann_json::nlohmann_json)
  fdi_set_warnings(fdi)
  install(TARGETS fdi EXPORT fdiTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
