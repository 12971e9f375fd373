#pragma once
/// \file raster_image.hpp
/// Decoding the images map_server YAML files point at: PGM (P5 binary, P2 ASCII; 8 and 16 bit) and
/// PNG (grey, grey+alpha, RGB, RGBA, palette; 16-bit samples are stripped to 8 bits as SDL_image does).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace holoplan::maps {

/// A decoded image, top row first, samples interleaved per pixel.
struct RasterImage {
  int width = 0;
  int height = 0;
  int channels = 1;        ///< 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA
  bool has_alpha = false;  ///< last channel is alpha
  int maxval = 255;        ///< largest sample value (PGM maxval; 255 for PNG)
  std::vector<std::uint16_t> samples;  ///< width * height * channels

  std::uint16_t sample(int col, int row_from_top, int channel) const {
    return samples[(static_cast<std::size_t>(row_from_top) * width + col) * channels + channel];
  }
};

/// Decodes PGM or PNG bytes (chosen by magic number). `name` is used in error messages.
/// Throws MapFileError on a wrong magic, bad header, truncated data or more than kMaxMapCells pixels.
RasterImage decode_image(const std::uint8_t* data, std::size_t size, const std::string& name);

/// Reads and decodes an image file. Throws MapFileError naming `path`.
RasterImage read_image(const std::string& path);

}  // namespace holoplan::maps
