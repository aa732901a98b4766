# Finds libnest2d, Cura's header-only nesting library (Debian: libnest2d-dev), with the Clipper backend
# and the NLopt optimiser it is packaged for. Debian's own Libnest2DConfig.cmake cannot be used: it
# asks for a package `clipper` that its bundled Findclipper.cmake reports as CLIPPER_FOUND, so
# find_package(Libnest2D) always fails. Defines the interface target Nest2D::Nest2D.
find_path(NEST2D_INCLUDE_DIR libnest2d/libnest2d.hpp)
find_path(NLOPT_CXX_INCLUDE_DIR nlopt.hpp)  # the optimiser's C++ header (Debian: libnlopt-cxx-dev)
find_package(Polyclipping QUIET)
find_package(NLopt QUIET CONFIG)
find_package(Threads QUIET)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Nest2D REQUIRED_VARS NEST2D_INCLUDE_DIR NLOPT_CXX_INCLUDE_DIR Polyclipping_FOUND NLopt_FOUND
                                  Threads_FOUND)

if(Nest2D_FOUND AND NOT TARGET Nest2D::Nest2D)
  add_library(Nest2D::Nest2D INTERFACE IMPORTED)
  set_target_properties(Nest2D::Nest2D PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${NEST2D_INCLUDE_DIR}"
    INTERFACE_COMPILE_DEFINITIONS "LIBNEST2D_THREADING_std;LIBNEST2D_GEOMETRIES_clipper;LIBNEST2D_OPTIMIZER_nlopt"
    INTERFACE_LINK_LIBRARIES "Polyclipping::Polyclipping;NLopt::nlopt;Threads::Threads")
endif()
mark_as_advanced(NEST2D_INCLUDE_DIR NLOPT_CXX_INCLUDE_DIR)
