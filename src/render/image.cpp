// EXR and PNG writing of rendered images.
#include "render/image.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>

#include <cstdio>
#include <cctype>

#include "image/png_io.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/output_path.h"

namespace felt {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  std::string tail = s.substr(s.size() - suffix.size());
  for (char& c : tail) c = char(std::tolower(static_cast<unsigned char>(c)));
  return tail == suffix;
}

void write_exr(const std::string& path, const Image& img) {
  write_atomically(path, [&](const std::string& temp) {
    try {
      Imf::Header header(img.width, img.height);
      const char* names[4] = {"R", "G", "B", "A"};
      for (const char* n : names) header.channels().insert(n, Imf::Channel(Imf::FLOAT));
      Imf::OutputFile file(temp.c_str(), header);
      Imf::FrameBuffer fb;
      const size_t xs = 4 * sizeof(float), ys = xs * size_t(img.width);
      for (int c = 0; c < 4; ++c)
        fb.insert(names[c], Imf::Slice(Imf::FLOAT, (char*)(img.rgba.data() + c), xs, ys));
      file.setFrameBuffer(fb);
      file.writePixels(img.height);
    } catch (const std::exception& e) {
      throw Error("cannot write '" + path + "': " + e.what());
    }
  });
}

}  // namespace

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
