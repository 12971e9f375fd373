// PGM and PNG decoding: formats, sample values, and bad files.
#include <png.h>

#include <cstdio>

#include "holoplan/maps/raster_image.hpp"
#include "io_test_util.hpp"

namespace holoplan::maps {
namespace {

using testing::map_error_of;
using testing::shared_maps;
using testing::TempDir;

RasterImage decode(const std::string& bytes) {
  return decode_image(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), "test.img");
}

// Writes a PNG with libpng; `samples` holds width*height*channels values at `bit_depth`.
void write_png(const std::string& path, int width, int height, int color_type, int bit_depth,
               const std::vector<std::uint16_t>& samples, const std::vector<png_color>& palette = {}) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (!palette.empty()) png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
  png_write_info(png, info);
  const int channels = samples.size() / (static_cast<std::size_t>(width) * height);
  const int bytes_per = bit_depth == 16 ? 2 : 1;
  std::vector<png_byte> row(static_cast<std::size_t>(width) * channels * bytes_per);
  for (int r = 0; r < height; ++r) {
    for (int i = 0; i < width * channels; ++i) {
      const std::uint16_t v = samples[static_cast<std::size_t>(r) * width * channels + i];
      if (bytes_per == 2) {
        row[2 * i] = static_cast<png_byte>(v >> 8);
        row[2 * i + 1] = static_cast<png_byte>(v & 0xff);
      } else {
        row[i] = static_cast<png_byte>(v);
      }
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

TEST(RasterImage, BinaryPgmWithCommentsKeepsRowsTopFirst) {
  const RasterImage img = decode(std::string("P5\n# a comment\n3 2\n# another\n255\n") + std::string("\x00\x10\x20\x30\x40\xff", 6));
  ASSERT_EQ(img.width, 3);
  ASSERT_EQ(img.height, 2);
  EXPECT_EQ(img.channels, 1);
  EXPECT_EQ(img.maxval, 255);
  EXPECT_EQ(img.sample(0, 0, 0), 0x00);
  EXPECT_EQ(img.sample(2, 0, 0), 0x20);
  EXPECT_EQ(img.sample(0, 1, 0), 0x30);
  EXPECT_EQ(img.sample(2, 1, 0), 0xff);
}

TEST(RasterImage, AsciiPgm) {
  const RasterImage img = decode("P2\n2 2 # size\n100\n0 50\n# row two\n99 100\n");
  EXPECT_EQ(img.maxval, 100);
  EXPECT_EQ(img.sample(1, 0, 0), 50);
  EXPECT_EQ(img.sample(1, 1, 0), 100);
}

TEST(RasterImage, SixteenBitPgmIsBigEndian) {
  const RasterImage img = decode(std::string("P5 2 1 65535\n") + std::string("\x12\x34\xff\xfe", 4));
  EXPECT_EQ(img.maxval, 65535);
  EXPECT_EQ(img.sample(0, 0, 0), 0x1234);
  EXPECT_EQ(img.sample(1, 0, 0), 0xfffe);
  const RasterImage ascii = decode("P2 1 1 1000 999");
  EXPECT_EQ(ascii.sample(0, 0, 0), 999);
}

TEST(RasterImage, PngGreyGreyAlphaRgbRgbaPaletteAnd16Bit) {
  TempDir dir;
  write_png(dir.file("g.png"), 2, 1, PNG_COLOR_TYPE_GRAY, 8, {10, 250});
  RasterImage img = read_image(dir.file("g.png"));
  EXPECT_EQ(img.channels, 1);
  EXPECT_FALSE(img.has_alpha);
  EXPECT_EQ(img.sample(1, 0, 0), 250);

  // Grey+alpha widens to RGBA as SDL_image (map_server's loader) does.
  write_png(dir.file("ga.png"), 1, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8, {40, 200});
  img = read_image(dir.file("ga.png"));
  ASSERT_EQ(img.channels, 4);
  EXPECT_TRUE(img.has_alpha);
  EXPECT_EQ(img.sample(0, 0, 0), 40);
  EXPECT_EQ(img.sample(0, 0, 2), 40);
  EXPECT_EQ(img.sample(0, 0, 3), 200);

  write_png(dir.file("rgb.png"), 1, 2, PNG_COLOR_TYPE_RGB, 8, {1, 2, 3, 4, 5, 6});
  img = read_image(dir.file("rgb.png"));
  ASSERT_EQ(img.channels, 3);
  EXPECT_EQ(img.sample(0, 1, 2), 6);

  write_png(dir.file("rgba.png"), 1, 1, PNG_COLOR_TYPE_RGB_ALPHA, 8, {1, 2, 3, 0});
  img = read_image(dir.file("rgba.png"));
  ASSERT_EQ(img.channels, 4);
  EXPECT_TRUE(img.has_alpha);
  EXPECT_EQ(img.sample(0, 0, 3), 0);

  write_png(dir.file("pal.png"), 2, 1, PNG_COLOR_TYPE_PALETTE, 8, {1, 0}, {{0, 0, 0}, {90, 120, 150}});
  img = read_image(dir.file("pal.png"));
  ASSERT_EQ(img.channels, 3);
  EXPECT_EQ(img.sample(0, 0, 0), 90);
  EXPECT_EQ(img.sample(0, 0, 2), 150);
  EXPECT_EQ(img.sample(1, 0, 1), 0);

  write_png(dir.file("g16.png"), 1, 1, PNG_COLOR_TYPE_GRAY, 16, {0xab12});
  img = read_image(dir.file("g16.png"));
  EXPECT_EQ(img.maxval, 255);
  EXPECT_EQ(img.sample(0, 0, 0), 0xab);  // stripped to the high byte
}

TEST(RasterImage, RealImages) {
  const RasterImage willow = read_image(shared_maps("ros_willow_2010_turtlebot/willow-2010-02-18-0.10.pgm"));
  EXPECT_EQ(willow.width, 566);
  EXPECT_EQ(willow.height, 608);
  const RasterImage stata = read_image(shared_maps("ros_stata_basement_mit/stata_basement.png"));
  EXPECT_EQ(stata.width, 1730);
  EXPECT_EQ(stata.height, 1300);
  EXPECT_EQ(stata.channels, 3);  // RGB with equal channels
  const RasterImage aws = read_image(shared_maps("ros_aws_small_warehouse_005/map_rotated.png"));
  EXPECT_EQ(aws.width, 286);
  EXPECT_EQ(aws.height, 423);
}

TEST(RasterImage, BadFilesNameTheFileAndProblem) {
  EXPECT_NE(map_error_of([] { decode("GIF89a"); }).find("bad magic"), std::string::npos);
  EXPECT_NE(map_error_of([] { decode(""); }).find("test.img"), std::string::npos);
  EXPECT_NE(map_error_of([] { decode("P5\n4 4\n255\n\x01\x02"); }).find("truncated"), std::string::npos);
  EXPECT_NE(map_error_of([] { decode("P5\n4 4\n"); }).find("truncated"), std::string::npos);
  EXPECT_NE(map_error_of([] { decode("P5\n0 4\n255\n"); }).find("empty"), std::string::npos);
  EXPECT_NE(map_error_of([] { decode("P5\n70000 70000\n255\n"); }).find("2^26"), std::string::npos);
  EXPECT_NE(map_error_of([] { decode("P5\n2 2\n0\n1234"); }).find("maxval"), std::string::npos);
  EXPECT_NE(map_error_of([] { decode("P2\n2 1\n10\n5 11"); }).find("exceeds maxval"), std::string::npos);
  EXPECT_NE(map_error_of([] { decode("P2\n2 1\n10\n5 x"); }).find("not a number"), std::string::npos);
  EXPECT_NE(map_error_of([] { decode("P2\n2 2\n10\n5 6 7"); }).find("truncated"), std::string::npos);
  EXPECT_NO_THROW(decode(std::string("P5 1 1 255\n\x07", 12)));  // header on one line is fine
}

TEST(RasterImage, TruncatedAndOversizedPng) {
  TempDir dir;
  std::vector<std::uint16_t> samples(64 * 64);
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i] = static_cast<std::uint16_t>((i * 37) % 251);
  write_png(dir.file("full.png"), 64, 64, PNG_COLOR_TYPE_GRAY, 8, samples);
  std::ifstream in(dir.file("full.png"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NO_THROW(decode(bytes));
  for (std::size_t cut : {std::size_t(8), std::size_t(20), bytes.size() / 2, bytes.size() - 13}) {
    const std::string msg = map_error_of([&] { decode(bytes.substr(0, cut)); });
    EXPECT_NE(msg.find("bad PNG"), std::string::npos) << "cut at " << cut << ": " << msg;
  }
  std::string corrupt = bytes;
  corrupt[corrupt.size() / 2] ^= 0x5a;
  EXPECT_NE(map_error_of([&] { decode(corrupt); }).find("bad PNG"), std::string::npos);

  // An IHDR claiming 20000 x 20000 pixels is refused before any pixel memory is taken.
  FILE* f = std::fopen(dir.file("huge.png").c_str(), "wb");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, 20000, 20000, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
  const std::string msg = map_error_of([&] { read_image(dir.file("huge.png")); });
  EXPECT_NE(msg.find("2^26"), std::string::npos) << msg;
  EXPECT_NE(msg.find("huge.png"), std::string::npos) << msg;
}

// Found by fuzz_image: an IHDR of 3573546753 x 4294704384 overflowed the size product (UB).
TEST(RasterImage, HugeIhdrSidesDoNotOverflowTheSizeCheck) {
  const std::string png("\x89PNG\r\n\x1a\n\x00\x00\x00\x0dIHDR\xd4\xff\xff\x01\xff\xfb\xfd\x00IE\x00\xbf", 28);
  EXPECT_NE(map_error_of([&] { decode(png); }).find("2^26"), std::string::npos);
  EXPECT_NE(map_error_of([] { decode("P5 999999999999 999999999999 255\n"); }).find("2^26"), std::string::npos);
}

// Writes a PNG with only its IHDR (no image data) of the given size and type to `path`.
void write_header_only_png(const std::string& path, png_uint_32 width, png_uint_32 height, int bit_depth, int color_type) {
  FILE* f = std::fopen(path.c_str(), "wb");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

// Issue 22 item 12: a 68-byte PNG declaring 16384 x 16383 16-bit RGB pixels took 1.6 GB before libpng
// found no data. The cap is 2^26 cells, and a header whose image data is too short to inflate to its
// size is refused before any pixel memory is taken.
TEST(RasterImage, HeaderLargerThanItsDataIsRefusedBeforeAllocating) {
  TempDir dir;
  write_header_only_png(dir.file("big.png"), 16384, 16383, 16, PNG_COLOR_TYPE_RGB);
  std::string msg = map_error_of([&] { read_image(dir.file("big.png")); });
  EXPECT_NE(msg.find("exceeds the limit of 2^26"), std::string::npos) << msg;
  write_header_only_png(dir.file("tall.png"), 4000, 4000, 8, PNG_COLOR_TYPE_GRAY);  // 16 M cells, under the cap
  msg = map_error_of([&] { read_image(dir.file("tall.png")); });
  EXPECT_NE(msg.find("tall.png: truncated PNG: 0 bytes of image data cannot hold 4000x4000 pixels"), std::string::npos)
      << msg;
  // PGM and ASCII PGM headers of 8000 x 8000 behind a few bytes.
  msg = map_error_of([] { decode("P5\n8000 8000\n255\nabc"); });
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  msg = map_error_of([] { decode("P2\n8000 8000\n255\n1 2 3\n"); });
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
}

TEST(RasterImage, MissingFileAndFolder) {
  EXPECT_NE(map_error_of([] { read_image("/nonexistent/map.pgm"); }).find("/nonexistent/map.pgm: cannot open"),
            std::string::npos);
  EXPECT_NE(map_error_of([] { read_image(shared_maps("")); }).find("folder"), std::string::npos);
}

}  // namespace
}  // namespace holoplan::maps
