// Rendered images and their output: premultiplied RGBA OpenEXR and 8-bit sRGB PNG.
#pragma once

#include <string>
#include <vector>

namespace felt {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgba;  // premultiplied, linear, rows top to bottom
  float* pixel(int x, int y) { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
  const float* pixel(int x, int y) const { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
};

// Throws felt::Error unless `path` names an image FELT writes (.exr or .png) in a
// folder it may write: checked before a render starts, not after it ends.
void check_image_path(const std::string& path);

// By extension: .exr (32-bit float RGBA, premultiplied) or .png (sRGB 8-bit, the
// volume composited over `background`, opaque). Written atomically.
void write_image(const std::string& path, const Image& image, const float background[3]);

// Expands one printf-style integer field (cloud.%04d.exr) with `frame`; a path without
// one is returned unchanged.
std::string frame_path(const std::string& pattern, int frame);

}  // namespace felt
