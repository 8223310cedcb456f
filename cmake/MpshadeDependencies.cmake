# Finds every third-party dependency, all of them from Debian's packages (ci/setup installs them).
# Nothing is downloaded: a missing package is a configure error that names the package to install.

find_package(PkgConfig REQUIRED)

macro(mpshade_require_pkgconfig prefix module debian_package)
  pkg_check_modules(${prefix} QUIET IMPORTED_TARGET GLOBAL ${module})
  if(NOT ${prefix}_FOUND)
    message(FATAL_ERROR "pkg-config module '${module}' not found: install the Debian package "
                        "'${debian_package}' (./ci/setup installs everything)")
  endif()
endmacro()

macro(mpshade_require_package name debian_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "CMake package '${name}' not found: install the Debian package "
                        "'${debian_package}' (./ci/setup installs everything)")
  endif()
endmacro()

mpshade_require_pkgconfig(OSMESA osmesa libosmesa6-dev)
mpshade_require_package(OpenImageIO libopenimageio-dev CONFIG)
# Debian 12's OpenImageIO config names /usr/include/opencv4, which exists only with libopencv-dev (OIIO's
# OpenCV interop headers, unused here); CMake refuses a target with a missing include directory.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_includes EXCLUDE REGEX "opencv4$")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_includes}")
mpshade_require_package(OpenEXR libopenexr-dev CONFIG)
mpshade_require_package(PNG libpng-dev)
# Debian 12 ships a broken CMake config for OpenColorIO (it refers to a missing path); pkg-config works.
mpshade_require_pkgconfig(OPENCOLORIO OpenColorIO libopencolorio-dev)
mpshade_require_package(GTest libgtest-dev)
mpshade_require_package(benchmark libbenchmark-dev)
mpshade_require_package(fmt libfmt-dev)
mpshade_require_package(nlohmann_json nlohmann-json3-dev)
mpshade_require_package(CLI11 libcli11-dev CONFIG)
mpshade_require_package(SQLite3 libsqlite3-dev)
find_package(Threads REQUIRED)

# Third-party headers are SYSTEM includes so that -Werror applies to our code only.
foreach(target PkgConfig::OSMESA OpenImageIO::OpenImageIO OpenEXR::OpenEXR PNG::PNG PkgConfig::OPENCOLORIO GTest::gtest GTest::gmock
               benchmark::benchmark fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11 SQLite::SQLite3)
  if(TARGET ${target})
    get_target_property(_includes ${target} INTERFACE_INCLUDE_DIRECTORIES)
    if(_includes)
      set_target_properties(${target} PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_includes}")
    endif()
  endif()
endforeach()
