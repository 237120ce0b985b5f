// EXR and PNG writing of rendered images.
#include "render/image.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <cctype>
#include <cstdio>
#include <filesystem>

#include "image/png_io.h"
#include "render/denoise.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/memory_limit.h"
#include "util/output_path.h"

namespace felt {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  std::string tail = s.substr(s.size() - suffix.size());
  for (char& c : tail) c = char(std::tolower(static_cast<unsigned char>(c)));
  return tail == suffix;
}

const char* const kChannels[4] = {"R", "G", "B", "A"};
// A strip's identity in its EXR header (Image::render_id, strip, strips).
const char* const kRenderAttribute = "felt.render";
const char* const kStripAttribute = "felt.strip";
const char* const kDenoiseAttribute = "felt.denoise";  // "after assembly", on strips

// Every channel of an image with where its pixel (0, y0) lies and its strides: the one
// description write_exr and read_strip share.
struct ChannelSlice {
  std::string name;
  char* base;
  size_t xs, ys;
};
std::vector<ChannelSlice> channel_slices(const Image& img) {
  std::vector<ChannelSlice> out;
  auto add = [&](const std::string& name, const float* first, size_t count) {
    const size_t xs = count * sizeof(float), ys = xs * size_t(img.width);
    // OpenEXR addresses pixel (x, y) of the data window at base + x xs + y ys.
    out.push_back({name, (char*)first - ptrdiff_t(img.y0) * ptrdiff_t(ys), xs, ys});
  };
  for (int c = 0; c < 4; ++c) add(kChannels[c], img.rgba.data() + c, 4);
  for (const ImageLayer& l : img.layers)
    for (size_t c = 0; c < l.channels.size(); ++c)
      add(l.name + "." + l.channels[c], l.values.data() + c, l.channels.size());
  return out;
}

void write_exr(const std::string& path, const Image& img) {
  write_atomically(path, [&](const std::string& temp) {
    try {
      const int full = img.full_height > 0 ? img.full_height : img.height;
      const Imath::Box2i display({0, 0}, {img.width - 1, full - 1});
      const Imath::Box2i data({0, img.y0}, {img.width - 1, img.y0 + img.height - 1});
      Imf::Header header(display, data);
      const std::vector<ChannelSlice> slices = channel_slices(img);
      for (const ChannelSlice& c : slices) header.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
      if (img.strips > 0) {
        header.insert(kRenderAttribute, Imf::StringAttribute(img.render_id));
        header.insert(kStripAttribute,
                      Imf::StringAttribute(std::to_string(img.strip) + "/" + std::to_string(img.strips)));
        if (img.denoise_after_assembly) header.insert(kDenoiseAttribute, Imf::StringAttribute("after assembly"));
      }
      Imf::OutputFile file(temp.c_str(), header);
      Imf::FrameBuffer fb;
      for (const ChannelSlice& c : slices) fb.insert(c.name, Imf::Slice(Imf::FLOAT, c.base, c.xs, c.ys));
      file.setFrameBuffer(fb);
      file.writePixels(img.height);
    } catch (const std::exception& e) { throw Error("cannot write '" + path + "': " + e.what()); }
  });
}

// One strip as written by write_exr.
Image read_strip(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i display = file.header().displayWindow(), data = file.header().dataWindow();
    for (const char* n : kChannels)
      if (!file.header().channels().findChannel(n)) throw Error("'" + path + "' has no channel " + n);
    if (display.min.x != 0 || display.min.y != 0 || data.min.x != 0 || data.max.x != display.max.x || data.min.y < 0 ||
        data.max.y > display.max.y || data.max.y < data.min.y)
      throw Error("'" + path + "' is not a strip of whole rows of an image (felt run --strip K/N writes them)");
    const auto* render = file.header().findTypedAttribute<Imf::StringAttribute>(kRenderAttribute);
    const auto* strip = file.header().findTypedAttribute<Imf::StringAttribute>(kStripAttribute);
    Image img;
    if (!render || !strip || std::sscanf(strip->value().c_str(), "%d/%d", &img.strip, &img.strips) != 2 ||
        !(img.strip >= 0 && img.strip < img.strips))
      throw Error("'" + path + "' does not say which render and strip it is (felt run --strip K/N writes that)");
    img.render_id = render->value();
    img.denoise_after_assembly = file.header().findTypedAttribute<Imf::StringAttribute>(kDenoiseAttribute) != nullptr;
    img.width = display.max.x + 1;
    img.full_height = display.max.y + 1;
    img.y0 = data.min.y;
    img.height = data.max.y - data.min.y + 1;
    // Its layers: the channels named layer.channel.
    size_t channels = 4;
    for (auto c = file.header().channels().begin(); c != file.header().channels().end(); ++c) {
      const std::string name = c.name();
      const size_t dot = name.rfind('.');
      if (dot == std::string::npos || dot == 0 || dot + 1 == name.size()) continue;
      const std::string layer = name.substr(0, dot);
      if (img.layers.empty() || img.layers.back().name != layer) img.layers.push_back({layer, {}, {}});
      img.layers.back().channels.push_back(name.substr(dot + 1));
      ++channels;
    }
    check_allocation(double(img.width) * double(img.height) * double(channels) * sizeof(float),
                     "the strip '" + path + "'");
    const size_t pixels = size_t(img.width) * size_t(img.height);
    img.rgba.assign(pixels * 4, 0.0f);
    for (ImageLayer& l : img.layers) l.values.assign(pixels * l.channels.size(), 0.0f);
    Imf::FrameBuffer fb;
    for (const ChannelSlice& c : channel_slices(img)) fb.insert(c.name, Imf::Slice(Imf::FLOAT, c.base, c.xs, c.ys));
    file.setFrameBuffer(fb);
    file.readPixels(data.min.y, data.max.y);
    return img;
  } catch (const Error&) { throw; } catch (const std::exception& e) {
    throw Error("cannot read the strip '" + path + "': " + e.what());
  }
}

}  // namespace

std::pair<int, int> strip_rows(int height, int strip, int strips, int tile) {
  const int tile_rows = (height + tile - 1) / tile;
  if (strips < 1 || strip < 0 || strip >= strips)
    throw Error("strip " + std::to_string(strip) + "/" + std::to_string(strips) +
                ": the strip must be K/N with 0 <= K < N");
  if (strips > tile_rows)
    throw Error("an image " + std::to_string(height) + " pixels tall has " + std::to_string(tile_rows) + " rows of " +
                std::to_string(tile) + "-pixel tiles: it splits into at most " + std::to_string(tile_rows) +
                " strips, not " + std::to_string(strips));
  const int a = int(int64_t(strip) * tile_rows / strips), b = int(int64_t(strip + 1) * tile_rows / strips);
  return {a * tile, std::min(height, b * tile)};
}

std::string strip_path(const std::string& path, int strip, int strips) {
  if (!ends_with(path, ".exr"))
    throw Error("render: --strip renders strips of an EXR image; '" + path +
                "' is not one (render to .exr, or give -o NAME.exr)");
  const size_t dot = path.size() - 4;
  return path.substr(0, dot) + ".strip" + std::to_string(strip) + "of" + std::to_string(strips) + path.substr(dot);
}

void assemble_strips(const std::vector<std::string>& strips, const std::string& path) {
  if (strips.empty()) throw Error("assemble: no strips given");
  if (!ends_with(path, ".exr")) throw Error("assemble: the whole image is an EXR file, not '" + path + "'");
  const std::filesystem::path target = check_output_path(path);
  // Assembling over one of the strips would lose it if anything went wrong after.
  for (const std::string& b : strips) {
    std::error_code ec;
    if (std::filesystem::equivalent(target, b, ec))
      throw Error("assemble: the whole image '" + path + "' would replace its strip '" + b + "'");
  }
  Image whole, first;
  std::vector<std::string> owner;  // which strip wrote each row
  for (const std::string& b : strips) {
    const Image strip = read_strip(b);
    if (whole.width == 0) {
      first = strip;
      first.rgba.clear();
      first.layers.clear();
      whole.width = strip.width;
      whole.height = strip.full_height;
      size_t channels = 4;
      for (const ImageLayer& l : strip.layers) channels += l.channels.size();
      check_allocation(double(whole.width) * double(whole.height) * double(channels) * sizeof(float),
                       "the assembled image");
      whole.rgba.assign(size_t(whole.width) * size_t(whole.height) * 4, 0.0f);
      for (const ImageLayer& l : strip.layers) whole.add_layer(l.name, l.channels);
      owner.assign(size_t(whole.height), std::string());
    } else if (strip.render_id != first.render_id) {
      throw Error("assemble: '" + b + "' is a strip of another render than '" + strips[0] +
                  "' (another script, params, frame or image)");
    } else if (strip.strips != first.strips) {
      throw Error("assemble: '" + b + "' is strip " + std::to_string(strip.strip) + " of " +
                  std::to_string(strip.strips) + ", '" + strips[0] + "' one of " + std::to_string(first.strips));
    } else if (strip.width != whole.width || strip.full_height != whole.height) {
      throw Error("assemble: '" + b + "' is a strip of a " + std::to_string(strip.width) + "x" +
                  std::to_string(strip.full_height) + " image, the others of a " + std::to_string(whole.width) + "x" +
                  std::to_string(whole.height) + " one");
    }
    for (int y = strip.y0; y < strip.y0 + strip.height; ++y) {
      if (!owner[size_t(y)].empty())
        throw Error("assemble: row " + std::to_string(y) + " is in both '" + owner[size_t(y)] + "' and '" + b + "'");
      owner[size_t(y)] = b;
    }
    std::copy(strip.rgba.begin(), strip.rgba.end(), whole.rgba.begin() + ptrdiff_t(strip.y0) * whole.width * 4);
    if (strip.layers.size() != whole.layers.size())
      throw Error("assemble: '" + b + "' has other layers than '" + strips[0] + "'");
    for (size_t k = 0; k < strip.layers.size(); ++k) {
      const ImageLayer &from = strip.layers[k], &to = whole.layers[k];
      if (from.name != to.name || from.channels != to.channels)
        throw Error("assemble: '" + b + "' has other layers than '" + strips[0] + "'");
      std::copy(from.values.begin(), from.values.end(),
                whole.layers[k].values.begin() + ptrdiff_t(strip.y0) * whole.width * ptrdiff_t(to.channels.size()));
    }
  }
  for (int y = 0; y < whole.height; ++y)
    if (owner[size_t(y)].empty())
      throw Error("assemble: no strip holds row " + std::to_string(y) + " (a strip is missing)");
  // The strips of one render agree on this (their render id hashes its settings).
  if (first.denoise_after_assembly) denoise(whole);
  write_exr(path, whole);
}

ImageLayer& Image::add_layer(const std::string& name, std::vector<std::string> channels) {
  ImageLayer l{name, std::move(channels), {}};
  l.values.assign(size_t(width) * size_t(height) * l.channels.size(), 0.0f);
  layers.push_back(std::move(l));
  return layers.back();
}

const ImageLayer* Image::layer(const std::string& name) const {
  for (const ImageLayer& l : layers)
    if (l.name == name) return &l;
  return nullptr;
}

void check_image_path(const std::string& path) {
  if (!ends_with(path, ".exr") && !ends_with(path, ".png"))
    throw Error("cannot write '" + path + "': the image name must end in .exr or .png");
  check_output_path(path);
}

void write_image(const std::string& path, const Image& img, const float background[3]) {
  check_image_path(path);
  if (ends_with(path, ".exr")) {
    write_exr(path, img);
    return;
  }
  std::vector<uint8_t> rgba(size_t(img.width) * size_t(img.height) * 4);
  for (size_t i = 0; i < size_t(img.width) * size_t(img.height); ++i) {
    const float* p = &img.rgba[4 * i];
    const float t = 1 - p[3];
    for (int c = 0; c < 3; ++c) rgba[4 * i + size_t(c)] = linear_to_srgb8(p[c] + t * background[c]);
    rgba[4 * i + 3] = 255;
  }
  write_png(path, img.width, img.height, rgba);
}

std::string frame_path(const std::string& pattern, int frame) {
  // The first %d, %4d or %04d field.
  for (size_t i = pattern.find('%'); i != std::string::npos; i = pattern.find('%', i + 1)) {
    size_t j = i + 1;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) ++j;
    if (j < pattern.size() && pattern[j] == 'd' && j - i <= 4) {
      char buf[64];
      std::snprintf(buf, sizeof buf, pattern.substr(i, j - i + 1).c_str(), frame);
      return pattern.substr(0, i) + buf + pattern.substr(j + 1);
    }
  }
  return pattern;
}

}  // namespace felt
