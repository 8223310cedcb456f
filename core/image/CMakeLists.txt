# core/image: float RGBA images, reading (PNG through libpng, OpenEXR through OpenEXR, other formats through the
# OpenImageIO module loaded on first use) and atomic writing, the OpenColorIO display transform.
# The OCIO config is compiled in (a generated source holding its text) so mpshade runs from any directory.
set(MPSHADE_OCIO_CONFIG ${CMAKE_CURRENT_SOURCE_DIR}/ocio/config.ocio)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MPSHADE_OCIO_CONFIG})
file(READ ${MPSHADE_OCIO_CONFIG} MPSHADE_OCIO_CONFIG_TEXT)
set(MPSHADE_OCIO_CONFIG_CPP ${CMAKE_CURRENT_BINARY_DIR}/shipped_ocio_config.cpp)
file(CONFIGURE OUTPUT ${MPSHADE_OCIO_CONFIG_CPP} CONTENT
"// Generated from core/image/ocio/config.ocio by core/image/CMakeLists.txt: do not edit.
#include <string_view>
namespace mpshade::image {
extern const std::string_view shipped_ocio_config;
const std::string_view shipped_ocio_config = R\"mpshade_ocio(@MPSHADE_OCIO_CONFIG_TEXT@)mpshade_ocio\";
}  // namespace mpshade::image
" @ONLY)

mpshade_add_library(mpshade_image
  SOURCES image.cpp srgb.cpp png_file.cpp exr_file.cpp image_io.cpp display_transform.cpp ${MPSHADE_OCIO_CONFIG_CPP}
  DEPENDS mpshade_support
  PRIVATE_DEPENDS PNG::PNG PkgConfig::OPENCOLORIO OpenEXR::OpenEXR ${CMAKE_DL_LIBS})
target_compile_definitions(mpshade_image PRIVATE MPSHADE_MODULE_DIRECTORY="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}")

# OpenImageIO is linked only into this module, which read_image loads with dlopen when a file is neither PNG nor
# OpenEXR: linking it into mpshade would cost every process start about 0.5 s (core/image/image_decoding.h).
add_library(mpshade_oiio_reader MODULE oiio_reader_module.cpp)
set_target_properties(mpshade_oiio_reader PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
mpshade_target_defaults(mpshade_oiio_reader)
target_link_libraries(mpshade_oiio_reader PRIVATE OpenImageIO::OpenImageIO)
# Everything that links mpshade_image can read any format only if the module is built too.
add_dependencies(mpshade_image mpshade_oiio_reader)
