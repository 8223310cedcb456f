// The version and git commit this build was made from (generated at build time).
#pragma once

namespace mpshade {

// Semantic version of the project, e.g. "0.1.0".
const char* build_version();
// Short git commit of the source tree, with "-dirty" when tracked files had local changes; "unknown" outside git.
const char* build_commit();

}  // namespace mpshade
