// The interface between read_image (image_io.cpp) and the OpenImageIO reader module (oiio_reader_module.cpp),
// a shared object loaded with dlopen the first time a file is neither PNG nor OpenEXR. image_decoding.h says
// why OpenImageIO is not linked into mpshade itself. Both sides are built by this project, in one build, so
// the interface passes C++ objects; the function is exported unmangled only so that dlsym can find it.
#pragma once

#include <string>

#include "core/image/image_decoding.h"

namespace mpshade::image {

// The module's file name, looked for in the build's lib folder beside the executable's bin folder.
inline constexpr const char* oiio_reader_module_file = "mpshade_oiio_reader.so";
inline constexpr const char* oiio_reader_entry_point = "mpshade_oiio_decode_v1";

// Decodes `path` into `decoded`; on failure returns false and sets `problem` (without the path). `check_size`
// may throw (ImageFileError): the exception leaves through the module, which holds nothing that would leak.
using OiioDecodeFunction = bool(const std::string& path, const DecodedSizeCheck& check_size, DecodedSamples& decoded,
                                std::string& problem);

}  // namespace mpshade::image
