// PGM (P5/P2, 8/16 bit) and PNG (libpng) decoding into RasterImage.
#include "holoplan/maps/raster_image.hpp"

#include <png.h>

#include <csetjmp>
#include <cstring>

#include "file_io.hpp"
#include "holoplan/maps/map_error.hpp"

namespace holoplan::maps {
namespace {

void check_size(long long width, long long height, const std::string& name) {
  if (width <= 0 || height <= 0)
    throw MapFileError(name, "image size " + std::to_string(width) + "x" + std::to_string(height) + " is empty");
  // Each side is bounded first so the product cannot overflow.
  if (width > kMaxMapCells || height > kMaxMapCells || width * height > kMaxMapCells)
    throw MapFileError(name, "image size " + std::to_string(width) + "x" + std::to_string(height) +
                                 " exceeds " + map_cells_limit_text());
}

// ---- PGM -------------------------------------------------------------------------------------------

class PgmCursor {
 public:
  PgmCursor(const std::uint8_t* data, std::size_t size, const std::string& name)
      : data_(data), size_(size), name_(name) {}

  void skip_space_and_comments() {
    while (pos_ < size_) {
      if (data_[pos_] == '#') {
        while (pos_ < size_ && data_[pos_] != '\n' && data_[pos_] != '\r') ++pos_;
      } else if (is_space(data_[pos_])) {
        ++pos_;
      } else {
        return;
      }
    }
  }

  /// A decimal header field or ASCII sample; `what` names it in errors.
  long long number(const char* what) {
    skip_space_and_comments();
    if (pos_ >= size_) throw MapFileError(name_, std::string("truncated: missing ") + what);
    if (data_[pos_] < '0' || data_[pos_] > '9')
      throw MapFileError(name_, std::string("bad PGM ") + what + ": not a number");
    long long v = 0;
    while (pos_ < size_ && data_[pos_] >= '0' && data_[pos_] <= '9') {
      v = v * 10 + (data_[pos_] - '0');
      if (v > (1LL << 40)) throw MapFileError(name_, std::string("bad PGM ") + what + ": too large");
      ++pos_;
    }
    if (pos_ < size_ && !is_space(data_[pos_]) && data_[pos_] != '#')
      throw MapFileError(name_, std::string("bad PGM ") + what + ": junk after number");
    return v;
  }

  /// The single whitespace byte that ends the header of a binary PGM.
  void end_of_header() {
    if (pos_ >= size_) throw MapFileError(name_, "truncated: no pixel data");
    ++pos_;
  }

  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return size_ - pos_; }
  void advance(std::size_t n) { pos_ += n; }

 private:
  static bool is_space(std::uint8_t c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }
  const std::uint8_t* data_;
  std::size_t size_;
  const std::string& name_;
  std::size_t pos_ = 2;  // after the magic
};

RasterImage decode_pgm(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const bool binary = data[1] == '5';
  PgmCursor cur(data, size, name);
  const long long width = cur.number("width");
  const long long height = cur.number("height");
  check_size(width, height, name);
  const long long maxval = cur.number("maxval");
  if (maxval < 1 || maxval > 65535)
    throw MapFileError(name, "bad PGM maxval " + std::to_string(maxval) + " (must be 1..65535)");

  RasterImage img;
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  img.channels = 1;
  img.maxval = static_cast<int>(maxval);
  const std::size_t n = static_cast<std::size_t>(width * height);
  if (binary) {
    cur.end_of_header();
    const std::size_t bytes_per = maxval > 255 ? 2 : 1;
    if (cur.remaining() < n * bytes_per)
      throw MapFileError(name, "truncated: " + std::to_string(n * bytes_per) + " pixel bytes expected, " +
                                   std::to_string(cur.remaining()) + " present");
    img.samples.resize(n);
    const std::uint8_t* p = data + cur.pos();
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned v = bytes_per == 2 ? (unsigned(p[2 * i]) << 8) | p[2 * i + 1] : p[i];
      if (v > static_cast<unsigned>(maxval))
        throw MapFileError(name, "pixel " + std::to_string(i) + " value " + std::to_string(v) + " exceeds maxval");
      img.samples[i] = static_cast<std::uint16_t>(v);
    }
  } else {
    // Reserve only what the file can hold, so a lying header cannot make us allocate a whole grid of samples.
    img.samples.reserve(std::min(n, cur.remaining() / 2 + 1));
    for (std::size_t i = 0; i < n; ++i) {
      const long long v = cur.number("pixel value");
      if (v > maxval)
        throw MapFileError(name, "pixel " + std::to_string(i) + " value " + std::to_string(v) + " exceeds maxval");
      img.samples.push_back(static_cast<std::uint16_t>(v));
    }
  }
  return img;
}

// ---- PNG -------------------------------------------------------------------------------------------

struct PngSource {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t pos;
};

struct PngFailure {
  std::jmp_buf jump;
  char message[256];
};

void png_read_memory(png_structp png, png_bytep out, png_size_t n) {
  auto* src = static_cast<PngSource*>(png_get_io_ptr(png));
  if (src->size - src->pos < n) png_error(png, "truncated PNG data");
  std::memcpy(out, src->data + src->pos, n);
  src->pos += n;
}

void png_fail(png_structp png, png_const_charp msg) {
  auto* failure = static_cast<PngFailure*>(png_get_error_ptr(png));
  std::snprintf(failure->message, sizeof failure->message, "%s", msg ? msg : "PNG error");
  std::longjmp(failure->jump, 1);
}

void png_warn(png_structp, png_const_charp) {}  // a library does not print; warnings are not errors

// Everything that must survive a longjmp lives in `out` / `rows` (owned by the caller's frame), so no
// destructor is skipped. Returns false with failure->message set on error.
bool decode_png_raw(PngSource* src, PngFailure* failure, RasterImage* out, std::vector<png_bytep>* rows,
                    long long* too_big_w, long long* too_big_h) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, failure, png_fail, png_warn);
  if (!png) {
    std::snprintf(failure->message, sizeof failure->message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(failure->message, sizeof failure->message, "out of memory");
    return false;
  }
  if (setjmp(failure->jump)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, src, png_read_memory);
  png_set_user_limits(png, 0x7fffffff, 0x7fffffff);
  png_set_chunk_malloc_max(png, 64u << 20);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info);
  const png_uint_32 h = png_get_image_height(png, info);
  if (static_cast<long long>(w) * h > kMaxMapCells) {
    *too_big_w = w;
    *too_big_h = h;
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  // As SDL_image (map_server's loader): 16-bit stripped to 8, low bit depths expanded, grey+alpha
  // widened to RGBA so its mean counts grey three times. Palettes are expanded to their colours
  // (SDL would average palette indices, which no map means).
  if (bit_depth == 16) png_set_strip_16(png);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (color_type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  const std::size_t rowbytes = png_get_rowbytes(png, info);
  if (channels < 1 || channels > 4 || rowbytes != static_cast<std::size_t>(w) * channels)
    png_error(png, "unsupported PNG pixel layout");
  const int out_type = png_get_color_type(png, info);
  out->width = static_cast<int>(w);
  out->height = static_cast<int>(h);
  out->channels = channels;
  out->has_alpha = (out_type & PNG_COLOR_MASK_ALPHA) != 0;
  out->maxval = 255;
  // Decode 8-bit rows into the tail of samples' storage viewed as bytes, then widen (see caller).
  out->samples.assign(static_cast<std::size_t>(w) * h * channels, 0);
  rows->resize(h);
  auto* base = reinterpret_cast<png_bytep>(out->samples.data());
  // 8-bit rows packed into the first half of the uint16 buffer.
  for (png_uint_32 r = 0; r < h; ++r) (*rows)[r] = base + static_cast<std::size_t>(r) * rowbytes;
  png_read_image(png, rows->data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

long long be32(const std::uint8_t* at) {
  return (static_cast<long long>(at[0]) << 24) | (at[1] << 16) | (at[2] << 8) | at[3];
}

// Sum of the IDAT chunks' lengths, walking the chunk list without decoding; -1 if it is cut short.
long long idat_bytes(const std::uint8_t* data, std::size_t size) {
  long long total = 0;
  for (std::size_t pos = 8; pos + 8 <= size;) {
    const long long length = be32(data + pos);
    if (std::memcmp(data + pos + 4, "IDAT", 4) == 0) total += length;
    if (std::memcmp(data + pos + 4, "IEND", 4) == 0) return total;
    pos += 12 + static_cast<std::size_t>(length);
  }
  return total;
}

// Deflate expands at most 1032:1 (a 258-byte match in under two bits), so a PNG whose image data is
// too short for its declared size is cut short or lying; it is rejected before the pixels are allocated.
constexpr long long kMaxDeflateRatio = 1032;

RasterImage decode_png(const std::uint8_t* data, std::size_t size, const std::string& name) {
  // IHDR is always the first chunk: check the size before libpng reads (possibly a lot of) chunks.
  if (size >= 26 && std::memcmp(data + 12, "IHDR", 4) == 0) {
    const long long w = be32(data + 16), h = be32(data + 20);
    check_size(w, h, name);
    const long long bit_depth = data[24];  // bits per sample: a pixel has one sample at least
    const long long raw_row = (w * bit_depth + 7) / 8 + 1;  // and each row a filter byte
    const long long idat = idat_bytes(data, size);
    if ((idat + 64) * kMaxDeflateRatio < h * raw_row)
      throw MapFileError(name, "truncated PNG: " + std::to_string(idat) + " bytes of image data cannot hold " +
                                   std::to_string(w) + "x" + std::to_string(h) + " pixels");
  }
  PngSource src{data, size, 0};
  PngFailure failure{};
  RasterImage img;
  std::vector<png_bytep> rows;
  long long too_big_w = 0, too_big_h = 0;
  if (!decode_png_raw(&src, &failure, &img, &rows, &too_big_w, &too_big_h)) {
    if (too_big_w > 0) check_size(too_big_w, too_big_h, name);
    throw MapFileError(name, std::string("bad PNG: ") + failure.message);
  }
  // Widen the packed bytes in place, from the back so nothing is overwritten before it is read.
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(img.samples.data());
  for (std::size_t i = img.samples.size(); i-- > 0;) img.samples[i] = bytes[i];
  return img;
}

}  // namespace

RasterImage decode_image(const std::uint8_t* data, std::size_t size, const std::string& name) {
  static constexpr std::uint8_t kPngMagic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size >= 8 && std::memcmp(data, kPngMagic, 8) == 0) return decode_png(data, size, name);
  if (size >= 2 && data[0] == 'P' && (data[1] == '5' || data[1] == '2')) return decode_pgm(data, size, name);
  throw MapFileError(name, "not a PGM (P5/P2) or PNG image: bad magic number");
}

RasterImage read_image(const std::string& path) {
  const std::vector<std::uint8_t> bytes = detail::read_file_bytes(path);
  return decode_image(bytes.data(), bytes.size(), path);
}

}  // namespace holoplan::maps
