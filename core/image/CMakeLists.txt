# core/image: float RGBA images, OpenImageIO reading and atomic writing, the OpenColorIO display transform.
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
  SOURCES image.cpp srgb.cpp exr_file.cpp image_io.cpp display_transform.cpp ${MPSHADE_OCIO_CONFIG_CPP}
  DEPENDS mpshade_support
  PRIVATE_DEPENDS OpenImageIO::OpenImageIO PkgConfig::OPENCOLORIO OpenEXR::OpenEXR)
