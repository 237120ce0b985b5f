// Reading an RGBA .exr back, for tests of what the renderer wrote.
#pragma once

#include <ImathBox.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <string>
#include <vector>

namespace felt::test {

// Pixels as RGBA floats, rows top to bottom.
inline std::vector<float> read_exr(const std::string& path, int& w, int& h) {
  Imf::InputFile file(path.c_str());
  const Imath::Box2i dw = file.header().dataWindow();
  w = dw.max.x - dw.min.x + 1;
  h = dw.max.y - dw.min.y + 1;
  std::vector<float> px(size_t(w) * size_t(h) * 4);
  Imf::FrameBuffer fb;
  const char* names[4] = {"R", "G", "B", "A"};
  for (int c = 0; c < 4; ++c)
    fb.insert(names[c],
              Imf::Slice(Imf::FLOAT, (char*)(px.data() + c), 4 * sizeof(float), 4 * sizeof(float) * size_t(w)));
  file.setFrameBuffer(fb);
  file.readPixels(dw.min.y, dw.max.y);
  return px;
}

}  // namespace felt::test
