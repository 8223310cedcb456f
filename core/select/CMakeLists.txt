mpshade_add_library(mpshade_select
  SOURCES tree_matcher.cpp gl12_rules.cpp gl12.cpp math_tables.cpp glsl.cpp glsl_partition.cpp program_limits.cpp
          combiners.cpp target.cpp rule_mutation.cpp stencil_conditions.cpp
  DEPENDS mpshade_ir mpshade_pass mpshade_support)
