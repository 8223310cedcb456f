# conformance/metrics: every verdict of the harness (FLIP, numeric metrics, ULP, NaN/Inf census, heatmaps).
mpshade_add_library(mpshade_metrics
  SOURCES separable_filter.cpp flip_color.cpp flip.cpp statistics.cpp heatmap.cpp numeric.cpp
  DEPENDS mpshade_image mpshade_support)
