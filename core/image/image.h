// The float RGBA image every stage of mpshade exchanges: renders, references, metric maps, heatmaps.
//
// Pixels are stored row by row, TOP row first (row 0 is the top of the picture, as in PNG and EXR files;
// glReadPixels returns the bottom row first, so the executor flips when it reads back). Channels are
// linear RGBA floats, in the range the producer gives them: an rgba8 render is in [0,1], an fp16 or fp32
// render may hold any float, NaN and infinity included. Nothing here clamps or converts.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace mpshade::image {

struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

class Image {
 public:
  Image() = default;
  // A width × height image filled with `fill`. Width and height must be positive.
  Image(int width, int height, Rgba fill = {});

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t pixel_count() const { return pixels_.size(); }

  // (x, y) with x to the right and y downward from the top-left pixel; checked in every build.
  Rgba& at(int x, int y);
  const Rgba& at(int x, int y) const;

  std::span<Rgba> pixels() { return pixels_; }
  std::span<const Rgba> pixels() const { return pixels_; }
  // The channels as one contiguous array of 4 × width × height floats (R, G, B, A per pixel).
  float* channel_data() { return &pixels_.data()->r; }
  const float* channel_data() const { return &pixels_.data()->r; }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<Rgba> pixels_;
};

static_assert(sizeof(Rgba) == 4 * sizeof(float), "Rgba must be four packed floats (channel_data relies on it)");

}  // namespace mpshade::image
