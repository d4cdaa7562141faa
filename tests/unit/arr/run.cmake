# fdi_cli_test() (tests/cli/CMakeLists.txt) runs run.cmake beside the calling CMakeLists: the
# runner of tests/cli.
include(${CMAKE_CURRENT_LIST_DIR}/../../cli/run.cmake)
