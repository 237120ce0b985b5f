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

void write_exr(const std::string& path, const Image& img) {
  write_atomically(path, [&](const std::string& temp) {
    try {
      const int full = img.full_height > 0 ? img.full_height : img.height;
      const Imath::Box2i display({0, 0}, {img.width - 1, full - 1});
      const Imath::Box2i data({0, img.y0}, {img.width - 1, img.y0 + img.height - 1});
      Imf::Header header(display, data);
      for (const char* n : kChannels) header.channels().insert(n, Imf::Channel(Imf::FLOAT));
      if (img.strips > 0) {
        header.insert(kRenderAttribute, Imf::StringAttribute(img.render_id));
        header.insert(kStripAttribute,
                      Imf::StringAttribute(std::to_string(img.strip) + "/" + std::to_string(img.strips)));
      }
      Imf::OutputFile file(temp.c_str(), header);
      Imf::FrameBuffer fb;
      const size_t xs = 4 * sizeof(float), ys = xs * size_t(img.width);
      // OpenEXR addresses pixel (x, y) of the data window at base + x xs + y ys.
      char* base = (char*)img.rgba.data() - ptrdiff_t(img.y0) * ptrdiff_t(ys);
      for (int c = 0; c < 4; ++c) fb.insert(kChannels[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys));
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
    img.width = display.max.x + 1;
    img.full_height = display.max.y + 1;
    img.y0 = data.min.y;
    img.height = data.max.y - data.min.y + 1;
    check_allocation(double(img.width) * double(img.height) * 4 * sizeof(float), "the strip '" + path + "'");
    img.rgba.assign(size_t(img.width) * size_t(img.height) * 4, 0.0f);
    Imf::FrameBuffer fb;
    const size_t xs = 4 * sizeof(float), ys = xs * size_t(img.width);
    char* base = (char*)img.rgba.data() - ptrdiff_t(img.y0) * ptrdiff_t(ys);
    for (int c = 0; c < 4; ++c) fb.insert(kChannels[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys));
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
      whole.width = strip.width;
      whole.height = strip.full_height;
      check_allocation(double(whole.width) * double(whole.height) * 4 * sizeof(float), "the assembled image");
      whole.rgba.assign(size_t(whole.width) * size_t(whole.height) * 4, 0.0f);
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
  }
  for (int y = 0; y < whole.height; ++y)
    if (owner[size_t(y)].empty())
      throw Error("assemble: no strip holds row " + std::to_string(y) + " (a strip is missing)");
  write_exr(path, whole);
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
