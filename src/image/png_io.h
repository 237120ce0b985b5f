// 8-bit PNG output (libpng), written atomically.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace felt {

// `rgba` holds width * height * 4 bytes, rows top to bottom.
void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba);

// Linear [0, 1] -> 8-bit sRGB.
uint8_t linear_to_srgb8(float v);

}  // namespace felt
