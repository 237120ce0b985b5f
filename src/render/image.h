// Rendered images and their output: premultiplied RGBA OpenEXR and 8-bit sRGB PNG.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace felt {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgba;  // premultiplied, linear, rows top to bottom
  // A band of a taller image (a farm tile): these rows are rows y0.. of an image
  // full_height tall (0: the image is whole). EXR keeps it as the data window.
  int y0 = 0, full_height = 0;
  float* pixel(int x, int y) { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
  const float* pixel(int x, int y) const { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
};

// Throws felt::Error unless `path` names an image FELT writes (.exr or .png) in a
// folder it may write: checked before a render starts, not after it ends.
void check_image_path(const std::string& path);

// By extension: .exr (32-bit float RGBA, premultiplied) or .png (sRGB 8-bit, the
// volume composited over `background`, opaque). Written atomically.
void write_image(const std::string& path, const Image& image, const float background[3]);

// The rows [begin, end) of band `band` of `bands` of an image `height` tall: whole tile
// rows of `tile` pixels, shared out evenly. felt::Error if there are more bands than
// tile rows.
std::pair<int, int> band_rows(int height, int band, int bands, int tile);

// cloud.exr -> cloud.tile2of8.exr: the file of band `band` of `bands`; felt::Error
// unless `path` names an EXR (a PNG cannot hold a band).
std::string band_path(const std::string& path, int band, int bands);

// Reads the bands (EXR files written from one render with felt run --tile K/N) and writes
// the whole image to `path`: the same pixels, and the same file, as the render written
// at once. felt::Error unless they are bands of one image that cover each row once.
void assemble_bands(const std::vector<std::string>& bands, const std::string& path);

// Expands one printf-style integer field (cloud.%04d.exr) with `frame`; a path without
// one is returned unchanged.
std::string frame_path(const std::string& pattern, int frame);

}  // namespace felt
