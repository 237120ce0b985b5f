// Rendered images and their output: premultiplied RGBA OpenEXR and 8-bit sRGB PNG.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace felt {

// Channels an image carries beside its RGBA (volpath's AOVs: albedo, depth, ...); EXR
// names them `name.channel` (albedo.R, depth.Z), OpenEXR's convention for layers.
struct ImageLayer {
  std::string name;
  std::vector<std::string> channels;
  std::vector<float> values;  // per pixel its channels in order, rows top to bottom
  float* at(size_t pixel) { return &values[pixel * channels.size()]; }
  const float* at(size_t pixel) const { return &values[pixel * channels.size()]; }
};

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgba;  // premultiplied, linear, rows top to bottom
  std::vector<ImageLayer> layers;
  // A layer of zeros over the image (a reference that the next add_layer may move), and
  // a layer by name (null if absent).
  ImageLayer& add_layer(const std::string& name, std::vector<std::string> channels);
  const ImageLayer* layer(const std::string& name) const;
  // A strip of a taller image (felt run --strip K/N): these rows are rows y0.. of an image
  // full_height tall (0: the image is whole). EXR keeps it as the data window.
  int y0 = 0, full_height = 0;
  // And which: strip `strip` of `strips` of the render `render_id` (felt run sets it from
  // the script, its params and the image's name). EXR keeps both in its header, so felt
  // assemble joins only strips of one render split one way.
  int strip = 0, strips = 0;
  std::string render_id;
  // A strip of a render asked to denoise (render/denoise.h): the filter runs on the
  // whole image, so felt assemble applies it after joining (EXR keeps this too).
  bool denoise_after_assembly = false;
  float* pixel(int x, int y) { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
  const float* pixel(int x, int y) const { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
};

// Throws felt::Error unless `path` names an image FELT writes (.exr or .png) in a
// folder it may write: checked before a render starts, not after it ends.
void check_image_path(const std::string& path);

// By extension: .exr (32-bit float RGBA, premultiplied) or .png (sRGB 8-bit, the
// volume composited over `background`, opaque). Written atomically.
void write_image(const std::string& path, const Image& image, const float background[3]);

// Renders march tiles of kTilePixels x kTilePixels (render/integrator.h); strips are
// whole rows of them.
constexpr int kTilePixels = 16;

// The rows [begin, end) of strip `strip` of `strips` of an image `height` tall: whole tile
// rows of `tile` pixels, shared out evenly. felt::Error if there are more strips than
// tile rows.
std::pair<int, int> strip_rows(int height, int strip, int strips, int tile);

// cloud.exr -> cloud.strip2of8.exr: the file of strip `strip` of `strips`; felt::Error
// unless `path` names an EXR (a PNG cannot hold a strip).
std::string strip_path(const std::string& path, int strip, int strips);

// Reads the strips (EXR files written from one render with felt run --strip K/N) and writes
// the whole image to `path`: the same pixels, and the same file, as the render written
// at once (denoised, when the render asked for it, as the whole render would be).
// felt::Error unless they are strips of one render, split one way, that cover each row
// once, and `path` is none of them.
void assemble_strips(const std::vector<std::string>& strips, const std::string& path);

// Expands one printf-style integer field (cloud.%04d.exr) with `frame`; a path without
// one is returned unchanged.
std::string frame_path(const std::string& pattern, int frame);

}  // namespace felt
