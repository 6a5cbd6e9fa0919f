#include "plv/drivers/euroc/png_gray.hpp"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>

namespace plv::drivers::euroc {
namespace {

constexpr std::uint32_t kMaxSide = 16384;

// libpng reports errors through a longjmp out of its own frames (and out of read_bytes): everything
// below that libpng can jump over is plain data, no object with a destructor.
struct Input {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t pos;
  char message[256];
};

void on_error(png_structp png, png_const_charp msg) {
  auto* in = static_cast<Input*>(png_get_error_ptr(png));
  std::snprintf(in->message, sizeof in->message, "%s", msg != nullptr ? msg : "libpng error");
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}  // e.g. a bad ancillary chunk: skipped, pixels unaffected

void read_bytes(png_structp png, png_bytep out, std::size_t n) {
  auto* in = static_cast<Input*>(png_get_io_ptr(png));
  if (n > in->size - in->pos) {
    std::snprintf(in->message, sizeof in->message, "truncated: the file ends after %zu bytes", in->size);
    png_longjmp(png, 1);
  }
  std::memcpy(out, in->data + in->pos, n);
  in->pos += n;
}

enum class Result { kOk, kTooLarge, kError };

// The libpng part. On kError, in->message holds the reason.
Result decode(Input* in, std::uint8_t* dst, std::size_t capacity, PngSize* header) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, in, on_error, on_warning);
  if (png == nullptr) {
    std::snprintf(in->message, sizeof in->message, "libpng: cannot create the read structure");
    return Result::kError;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(in->message, sizeof in->message, "libpng: cannot create the info structure");
    return Result::kError;
  }
  if (setjmp(png_jmpbuf(png)) != 0) {
    png_destroy_read_struct(&png, &info, nullptr);
    return Result::kError;
  }
  png_set_user_limits(png, kMaxSide, kMaxSide);
  // Every ancillary chunk (text, gamma, ICC profile, ...) is skipped unread: the pixels are the file's
  // own, and a corrupt chunk length cannot make libpng allocate (and clear) up to 2 GB for a text
  // chunk before it finds the file too short (its length limit is only a warning). tRNS (grey: 2
  // bytes, ignored here) is still parsed by libpng.
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, nullptr, -1);
  png_set_read_fn(png, in, read_bytes);
  png_read_info(png, info);
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, colour_type = 0, interlace = 0;
  png_get_IHDR(png, info, &width, &height, &bit_depth, &colour_type, &interlace, nullptr, nullptr);
  header->width = width;
  header->height = height;
  Result r = Result::kOk;
  if (bit_depth != 8 || colour_type != PNG_COLOR_TYPE_GRAY) {
    std::snprintf(in->message, sizeof in->message,
                  "unsupported format: bit depth %d, colour type %d (only 8-bit greyscale)", bit_depth, colour_type);
    r = Result::kError;
  } else if (interlace != PNG_INTERLACE_NONE) {
    std::snprintf(in->message, sizeof in->message, "unsupported: interlaced");
    r = Result::kError;
  } else if (header->bytes() > capacity) {
    r = Result::kTooLarge;
  } else {
    for (png_uint_32 y = 0; y < height; ++y) png_read_row(png, dst + static_cast<std::size_t>(y) * width, nullptr);
    png_read_end(png, nullptr);  // the chunks after the image data, up to IEND (a cut file fails here)
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return r;
}

}  // namespace

bool decode_png_gray8(const std::uint8_t* data, std::size_t size, std::uint8_t* dst, std::size_t capacity,
                      PngSize* header, std::string* error) {
  *header = PngSize{};
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size < 8 || std::memcmp(data, kSignature, 8) != 0) {
    *error = "not a PNG file (bad signature)";
    return false;
  }
  Input in{data, size, 0, {}};
  switch (decode(&in, dst, capacity, header)) {
    case Result::kOk: return true;
    case Result::kTooLarge:
      *error = "the " + std::to_string(header->width) + "x" + std::to_string(header->height) + " image needs " +
               std::to_string(header->bytes()) + " bytes, the buffer holds " + std::to_string(capacity);
      return false;
    case Result::kError: break;
  }
  *error = in.message;
  return false;
}

bool read_file_bytes(const std::string& path, std::vector<std::uint8_t>* bytes, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    *error = "cannot open: " + std::string(std::strerror(errno));
    return false;
  }
  bool ok = std::fseek(f, 0, SEEK_END) == 0;
  const long end = ok ? std::ftell(f) : -1;
  ok = ok && end >= 0 && std::fseek(f, 0, SEEK_SET) == 0;
  if (ok) {
    bytes->resize(static_cast<std::size_t>(end));
    ok = std::fread(bytes->data(), 1, bytes->size(), f) == bytes->size();
  }
  if (!ok) *error = "cannot read: " + std::string(std::ferror(f) != 0 ? std::strerror(errno) : "short read");
  std::fclose(f);
  return ok;
}

bool read_png_gray8(const std::string& path, cv::Mat* out, std::string* error) {
  std::vector<std::uint8_t> bytes;
  PngSize size;
  if (!read_file_bytes(path, &bytes, error)) {
    *error = path + ": " + *error;
    return false;
  }
  // The header first (capacity 0), then the pixels into an image of that size.
  if (!decode_png_gray8(bytes.data(), bytes.size(), nullptr, 0, &size, error) && size.bytes() == 0) {
    *error = path + ": " + *error;
    return false;
  }
  cv::Mat img(static_cast<int>(size.height), static_cast<int>(size.width), CV_8UC1);
  if (!decode_png_gray8(bytes.data(), bytes.size(), img.data, size.bytes(), &size, error)) {
    *error = path + ": " + *error;
    return false;
  }
  *out = img;
  return true;
}

}  // namespace plv::drivers::euroc
