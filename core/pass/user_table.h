// How the description of a shader's own lookup table starts (ISL `lookup(FB, table)`; pass::LookupTable's
// `function`, "user table greentable"): such a table is the shader's meaning, which the reference looks up
// exactly as the passes do, not an approximation the compiler chose (the math tables of core/select are).
#pragma once

#include <string_view>

namespace mpshade::pass {

inline constexpr std::string_view user_table_prefix = "user table ";

}  // namespace mpshade::pass
