# Finds Debian's cpp-httplib (libcpp-httplib-dev): the header and, since
# Debian builds it in split mode, the shared library holding its
# implementation. Defines httplib_FOUND and the imported target
# httplib::httplib with the compile definitions its pkg-config file states
# (the header declares different classes with and without them).
find_path(httplib_INCLUDE_DIR httplib.h)
find_library(httplib_LIBRARY NAMES cpp-httplib)
if(httplib_INCLUDE_DIR AND EXISTS ${httplib_INCLUDE_DIR}/httplib.h)
  file(STRINGS ${httplib_INCLUDE_DIR}/httplib.h httplib_version_line
       REGEX "^#define CPPHTTPLIB_VERSION \"[0-9.]+\"")
  string(REGEX REPLACE ".*\"([0-9.]+)\".*" "\\1" httplib_VERSION "${httplib_version_line}")
endif()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(httplib REQUIRED_VARS httplib_LIBRARY httplib_INCLUDE_DIR
                                  VERSION_VAR httplib_VERSION)
if(httplib_FOUND AND NOT TARGET httplib::httplib)
  add_library(httplib::httplib UNKNOWN IMPORTED)
  set_target_properties(httplib::httplib PROPERTIES
    IMPORTED_LOCATION ${httplib_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${httplib_INCLUDE_DIR})
  # Debian's library is built with OpenSSL, zlib and Brotli support
  # (cpp-httplib.pc's Cflags): the header must see the same definitions, or
  # its classes' layouts differ from the library's.
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(httplib_PC QUIET cpp-httplib)
  endif()
  if(httplib_PC_FOUND)
    set(httplib_definitions ${httplib_PC_CFLAGS_OTHER})
    list(FILTER httplib_definitions INCLUDE REGEX "^-D")
    list(TRANSFORM httplib_definitions REPLACE "^-D" "")
  else()
    set(httplib_definitions CPPHTTPLIB_OPENSSL_SUPPORT CPPHTTPLIB_ZLIB_SUPPORT
                            CPPHTTPLIB_BROTLI_SUPPORT)
  endif()
  set_target_properties(httplib::httplib PROPERTIES
    INTERFACE_COMPILE_DEFINITIONS "${httplib_definitions}")
endif()
mark_as_advanced(httplib_INCLUDE_DIR httplib_LIBRARY)
