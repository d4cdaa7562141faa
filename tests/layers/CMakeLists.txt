# The layering check: a layer includes only headers of the layers and libraries it links.
#
# At the end of the configure step (deferred, so that every target_link_libraries has run) this
# writes the link graph of the project's targets -- SOURCES, SOURCE_DIR, LINK_LIBRARIES,
# INTERFACE_LINK_LIBRARIES, INTERFACE_INCLUDE_DIRECTORIES, aliases -- to
# ${CMAKE_CURRENT_BINARY_DIR}/link_graph.txt; scripts/check_layers.py reads it with every
# #include of the checked targets (the library layers, solvers/, lib/runtime, tools/ and python/; the test
# and benchmark executables of tests/unit/ and bench/, marked TEST) and fails naming file:line.
# The graph is CMake's own, not a copy: a link edited in lib/CMakeLists.txt is what the check sees
# after the next configure.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "fdi: layering check skipped (no Python 3 interpreter)")
  return()
endif()

# _fdi_layers_collect(<dir> <out>): the build-system targets defined in <dir> and below.
function(_fdi_layers_collect dir out)
  get_property(_t DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(_subs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(s IN LISTS _subs)
    _fdi_layers_collect(${s} _more)
    list(APPEND _t ${_more})
  endforeach()
  set(${out} ${_t} PARENT_SCOPE)
endfunction()

# _fdi_layers_write(<file>): the graph, one "<target> TAB <property> TAB <value>" per line.
# Checked: the targets whose sources lie in lib/, solvers/, tools/ or python/, and (marked TEST: only their
# includes are checked, they may link any layer) the executables of tests/unit/ and bench/.
# Recorded: those and every target they reach through their links (imported ones included).
function(_fdi_layers_write file)
  _fdi_layers_collect(${PROJECT_SOURCE_DIR} _all)
  set(_queue "")
  set(_tests "")
  set(_lines "# fdi link graph, written by tests/layers/CMakeLists.txt at configure time\n")
  foreach(t IN LISTS _all)
    get_target_property(_dir ${t} SOURCE_DIR)
    file(RELATIVE_PATH _rel ${PROJECT_SOURCE_DIR} ${_dir})
    get_target_property(_type ${t} TYPE)
    if(_rel MATCHES "^(lib|solvers|tools|python)(/|$)" AND NOT _type STREQUAL "UTILITY")
      string(APPEND _lines "${t}\tCHECK\t1\n")
      list(APPEND _queue ${t})
    elseif(_rel MATCHES "^(tests/unit|bench)/" AND _type STREQUAL "EXECUTABLE")
      string(APPEND _lines "${t}\tCHECK\t1\n${t}\tTEST\t1\n")
      list(APPEND _queue ${t})
      list(APPEND _tests ${t})
    endif()
  endforeach()
  set(_done "")
  while(_queue)
    list(POP_FRONT _queue t)
    if(t IN_LIST _done OR NOT TARGET ${t})
      continue()
    endif()
    list(APPEND _done ${t})
    get_target_property(_aliased ${t} ALIASED_TARGET)
    if(_aliased)
      string(APPEND _lines "${t}\tALIAS\t${_aliased}\n")
      list(APPEND _queue ${_aliased})
      continue()
    endif()
    get_target_property(_type ${t} TYPE)
    set(_props INTERFACE_LINK_LIBRARIES INTERFACE_INCLUDE_DIRECTORIES)
    if(NOT _type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(_imported ${t} IMPORTED)
      if(NOT _imported)
        list(APPEND _props SOURCES SOURCE_DIR LINK_LIBRARIES)
      endif()
      if(t IN_LIST _tests)
        list(APPEND _props INCLUDE_DIRECTORIES)  # a test's own (e.g. tests/support, a test folder)
      endif()
    endif()
    get_target_property(_imported ${t} IMPORTED)
    if(_imported)
      string(APPEND _lines "${t}\tIMPORTED\t1\n")
    endif()
    foreach(p IN LISTS _props)
      get_target_property(_v ${t} ${p})
      if(_v)
        if(p STREQUAL "SOURCES")
          set(_abs "")
          foreach(s IN LISTS _v)
            if(NOT IS_ABSOLUTE ${s} AND NOT s MATCHES "^\\$<")
              get_target_property(_sd ${t} SOURCE_DIR)
              set(s ${_sd}/${s})
            endif()
            list(APPEND _abs ${s})
          endforeach()
          set(_v "${_abs}")
        endif()
        string(REPLACE "\n" " " _v "${_v}")
        string(APPEND _lines "${t}\t${p}\t${_v}\n")
      endif()
      if(p MATCHES "LINK_LIBRARIES$" AND _v)
        foreach(item IN LISTS _v)
          # $<LINK_ONLY:x>, $<BUILD_INTERFACE:x>: follow x (the script decides what it means).
          string(REGEX REPLACE "^\\$<[A-Z_]+:(.*)>$" "\\1" item "${item}")
          string(REGEX REPLACE "^\\$<[A-Z_]+:(.*)>$" "\\1" item "${item}")
          if(TARGET ${item})
            list(APPEND _queue ${item})
          endif()
        endforeach()
      endif()
    endforeach()
  endwhile()
  file(WRITE ${file} "${_lines}")
endfunction()

set(_graph ${CMAKE_CURRENT_BINARY_DIR}/link_graph.txt)
cmake_language(EVAL CODE "cmake_language(DEFER DIRECTORY [[${PROJECT_SOURCE_DIR}]] CALL _fdi_layers_write [[${_graph}]])")

# Floors, from globs of the source tree (not from the graph), so that a graph writer that misses
# targets or sources fails the check instead of passing it: every layer of lib/src/<layer>/ with
# sources that the build defines, the runtime, solvers/ and tools/fdi must be checked, and the
# checked (non-test) targets must hold at least the .cpp/.c files of those directories.
set(_required "")
set(_nfiles 0)
file(GLOB _layer_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/lib/src/*)
foreach(d IN LISTS _layer_dirs)
  get_filename_component(_layer ${d} NAME)
  file(GLOB _src ${d}/*.cpp)
  if(_src AND TARGET fdi_${_layer})
    list(APPEND _required fdi_${_layer})
    list(LENGTH _src _n)
    math(EXPR _nfiles "${_nfiles} + ${_n}")
  endif()
endforeach()
foreach(_pair IN ITEMS "fdi_runtime:lib/runtime/src/*.cpp" "fdi_runtime_cgen:lib/runtime/tools/*.cpp"
                       "fdi_runtime_example:lib/runtime/examples/*.c" "fdi_solvers:solvers/src/*.cpp"
                       "fdi:tools/fdi/*.cpp")
  string(REPLACE ":" ";" _pair "${_pair}")
  list(GET _pair 0 _t)
  list(GET _pair 1 _glob)
  if(TARGET ${_t})
    file(GLOB _src ${PROJECT_SOURCE_DIR}/${_glob})
    list(APPEND _required ${_t})
    list(LENGTH _src _n)
    math(EXPR _nfiles "${_nfiles} + ${_n}")
  endif()
endforeach()
string(REPLACE ";" "," _required_arg "${_required}")

# Passes on the tree as it is.
add_test(NAME layers.check
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
                 --graph ${_graph} --root ${PROJECT_SOURCE_DIR}
                 --require-targets ${_required_arg} --min-files ${_nfiles})
# Fails on planted violations: a small tree (fixture/) whose graph is written by hand; the
# driver requires exit status 1 and every expected file:line message (expected.txt).
add_test(NAME layers.planted_violations
         COMMAND ${CMAKE_COMMAND}
                 -DPYTHON=${Python3_EXECUTABLE}
                 -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/check_layers.py
                 -DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/fixture
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_violations.cmake)
set_tests_properties(layers.check layers.planted_violations PROPERTIES LABELS "layers")
