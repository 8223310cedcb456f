mpshade_add_gtest(metrics_tests
  SOURCES flip_color_test.cpp flip_kernels_test.cpp separable_filter_test.cpp flip_test.cpp hdr_flip_test.cpp
          statistics_test.cpp numeric_test.cpp heatmap_test.cpp
  DEPENDS mpshade_metrics
  LABELS "unit;metrics")
