# FindSuiteSparse.cmake -- Debian's SuiteSparse 5.x ships no CMake package configuration.
#
#   find_package(SuiteSparse REQUIRED COMPONENTS CXSparse [CHOLMOD UMFPACK SPQR KLU ...])
#
# Defines, for each component found, the imported target SuiteSparse::<Component> and
# SuiteSparse_<Component>_FOUND; SuiteSparse_INCLUDE_DIR is the header directory
# (/usr/include/suitesparse on Debian). Components map to libraries as
#   CXSparse -> cxsparse (CSparse with int/long, real/complex; header cs.h)
#   CHOLMOD -> cholmod, UMFPACK -> umfpack, SPQR -> spqr, KLU -> klu, AMD -> amd, COLAMD -> colamd,
#   Config -> suitesparseconfig (always searched; the others depend on it).

include(FindPackageHandleStandardArgs)

find_path(SuiteSparse_INCLUDE_DIR NAMES SuiteSparse_config.h
          PATH_SUFFIXES suitesparse include/suitesparse)

set(_fdi_ss_header_CXSparse cs.h)
set(_fdi_ss_header_CHOLMOD cholmod.h)
set(_fdi_ss_header_UMFPACK umfpack.h)
set(_fdi_ss_header_SPQR SuiteSparseQR.hpp)
set(_fdi_ss_header_KLU klu.h)
set(_fdi_ss_header_AMD amd.h)
set(_fdi_ss_header_COLAMD colamd.h)
set(_fdi_ss_header_Config SuiteSparse_config.h)

find_library(SuiteSparse_Config_LIBRARY NAMES suitesparseconfig)
if(SuiteSparse_INCLUDE_DIR AND SuiteSparse_Config_LIBRARY AND NOT TARGET SuiteSparse::Config)
  add_library(SuiteSparse::Config UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::Config PROPERTIES
    IMPORTED_LOCATION "${SuiteSparse_Config_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
endif()
if(SuiteSparse_Config_LIBRARY)
  set(SuiteSparse_Config_FOUND TRUE)
endif()

foreach(_c IN LISTS SuiteSparse_FIND_COMPONENTS)
  if(_c STREQUAL "Config")
    continue()
  endif()
  string(TOLOWER "${_c}" _lib)
  if(NOT DEFINED _fdi_ss_header_${_c})
    message(FATAL_ERROR "FindSuiteSparse: unknown component '${_c}'")
  endif()
  find_library(SuiteSparse_${_c}_LIBRARY NAMES ${_lib})
  if(SuiteSparse_${_c}_LIBRARY AND SuiteSparse_INCLUDE_DIR
     AND EXISTS "${SuiteSparse_INCLUDE_DIR}/${_fdi_ss_header_${_c}}")
    set(SuiteSparse_${_c}_FOUND TRUE)
    if(NOT TARGET SuiteSparse::${_c})
      add_library(SuiteSparse::${_c} UNKNOWN IMPORTED)
      set_target_properties(SuiteSparse::${_c} PROPERTIES
        IMPORTED_LOCATION "${SuiteSparse_${_c}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES SuiteSparse::Config)
    endif()
  else()
    set(SuiteSparse_${_c}_FOUND FALSE)
  endif()
endforeach()

find_package_handle_standard_args(SuiteSparse
  REQUIRED_VARS SuiteSparse_INCLUDE_DIR SuiteSparse_Config_LIBRARY
  HANDLE_COMPONENTS)
mark_as_advanced(SuiteSparse_INCLUDE_DIR SuiteSparse_Config_LIBRARY)
