# find_imported_library(NAME HEADER LIBRARY [PATH_SUFFIX DIR]), for the Find modules of libraries that
# ship a pkg-config file but no CMake package: finds HEADER (under DIR when given) and LIBRARY, sets
# NAME_FOUND as find_package expects and defines the imported target NAME::NAME.
macro(find_imported_library name header library)
  cmake_parse_arguments(_imported "" "PATH_SUFFIX" "" ${ARGN})
  string(TOUPPER ${name} _imported_prefix)
  find_path(${_imported_prefix}_INCLUDE_DIR ${header} PATH_SUFFIXES ${_imported_PATH_SUFFIX})
  find_library(${_imported_prefix}_LIBRARY ${library})
  include(FindPackageHandleStandardArgs)
  find_package_handle_standard_args(${name} REQUIRED_VARS ${_imported_prefix}_LIBRARY ${_imported_prefix}_INCLUDE_DIR)
  if(${name}_FOUND AND NOT TARGET ${name}::${name})
    add_library(${name}::${name} UNKNOWN IMPORTED)
    set_target_properties(${name}::${name} PROPERTIES
      IMPORTED_LOCATION "${${_imported_prefix}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${${_imported_prefix}_INCLUDE_DIR}")
  endif()
  mark_as_advanced(${_imported_prefix}_INCLUDE_DIR ${_imported_prefix}_LIBRARY)
endmacro()
