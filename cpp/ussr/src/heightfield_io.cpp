// SPDX-License-Identifier: MIT
// Height grids from files: grayscale PNG (libpng), NumPy .npy, CSV; and inline text.
#include "heightfield_io.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "ussr/error.h"
#include "ussr/terrain.h"
#include "xml_util.h"

namespace ussr {

namespace {

[[noreturn]] void bad(const std::string& why) { throw std::invalid_argument(why); }

// the grid's size within the bounds, checked before anything is stored
void check_grid(long long rows, long long cols) {
  if (rows < 2 || cols < 2) bad(cat(rows, " x ", cols, " samples; a height field needs at least 2 rows and 2 columns"));
  if (rows > kMaxHeightfieldSide || cols > kMaxHeightfieldSide || rows * cols > kMaxHeightfieldSamples)
    bad(cat(rows, " x ", cols, " samples, more than a height field may have (at most ", kMaxHeightfieldSide,
            " along a side and ", kMaxHeightfieldSamples, " in all)"));
}

bool to_number(const std::string& text, double& v) {
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s, &end);
  return end != s && *end == '\0' && errno != ERANGE && std::isfinite(v);
}

// ---- PNG ---------------------------------------------------------------------------------------

struct PngInput {
  const unsigned char* data;
  size_t size, pos;
  char message[256];
};

void png_read_memory(png_structp png, png_bytep out, png_size_t n) {
  auto* in = static_cast<PngInput*>(png_get_io_ptr(png));
  if (n > in->size - in->pos) png_error(png, "the file ends early (a truncated PNG)");
  std::memcpy(out, in->data + in->pos, n);
  in->pos += n;
}

void png_fail(png_structp png, png_const_charp msg) {
  auto* in = static_cast<PngInput*>(png_get_error_ptr(png));
  std::snprintf(in->message, sizeof in->message, "%s", msg);
  png_longjmp(png, 1);
}

void png_ignore_warning(png_structp, png_const_charp) {}  // e.g. colour profile remarks: not our concern

// libpng reports errors by longjmp back to setjmp in this function: only plain data lives in its frame
// (the buffers belong to the caller), so the jump skips no destructor. Returns false with in->message set.
bool decode_png(PngInput* in, std::vector<unsigned char>* pixels, std::vector<png_bytep>* rows, int* width, int* height,
                int* depth) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, in, png_fail, png_ignore_warning);
  if (!png) return std::snprintf(in->message, sizeof in->message, "libpng could not start"), false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return std::snprintf(in->message, sizeof in->message, "libpng could not start"), false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, in, png_read_memory);
  // libpng refuses larger images itself, before allocating their rows
  png_set_user_limits(png, kMaxHeightfieldSide, kMaxHeightfieldSide);
  png_read_info(png, info);
  const int type = png_get_color_type(png, info);
  if (type != PNG_COLOR_TYPE_GRAY && type != PNG_COLOR_TYPE_GRAY_ALPHA)
    png_error(png, "a colour image; a height field needs a grayscale PNG (8 or 16 bits)");
  *width = static_cast<int>(png_get_image_width(png, info));
  *height = static_cast<int>(png_get_image_height(png, info));
  if (static_cast<long long>(*width) * *height > kMaxHeightfieldSamples || *width < 2 || *height < 2)
    png_error(png, "an image of a size out of range");  // read_png checked the size already
  *depth = png_get_bit_depth(png, info);
  if (*depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_strip_alpha(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const size_t stride = png_get_rowbytes(png, info);
  pixels->assign(stride * static_cast<size_t>(*height), 0);
  rows->resize(static_cast<size_t>(*height));
  for (int r = 0; r < *height; ++r) (*rows)[r] = pixels->data() + stride * static_cast<size_t>(r);
  png_read_image(png, rows->data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

HeightGrid read_png(const std::string& bytes) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    bad("not a PNG image (the file does not start with the PNG signature)");
  // the size from the header chunk (IHDR, first after the signature), checked before libpng allocates
  const auto* u = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() >= 24 && bytes.compare(12, 4, "IHDR") == 0) {
    auto be32 = [&](size_t at) {
      return (static_cast<long long>(u[at]) << 24) | (u[at + 1] << 16) | (u[at + 2] << 8) | u[at + 3];
    };
    const long long width = be32(16), height = be32(20);
    if (width > kMaxHeightfieldSide || height > kMaxHeightfieldSide)
      bad(cat("a ", width, " x ", height, " image, larger than a height field may be (at most ", kMaxHeightfieldSide,
              " pixels along a side and ", kMaxHeightfieldSamples, " in all)"));
    check_grid(height, width);
  }
  PngInput in{u, bytes.size(), 0, {0}};
  std::vector<unsigned char> pixels;
  std::vector<png_bytep> rows;
  int w = 0, h = 0, depth = 0;
  if (!decode_png(&in, &pixels, &rows, &w, &h, &depth)) bad(cat("not a readable PNG image (libpng: ", in.message, ")"));
  HeightGrid g;
  g.rows = h, g.cols = w;
  g.full_scale = depth == 16 ? 65535 : 255;
  g.values.resize(static_cast<size_t>(w) * h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const unsigned char* p = rows[r];
      // 16-bit samples are big-endian in a PNG
      g.values[static_cast<size_t>(r) * w + c] = depth == 16 ? p[2 * c] * 256.0 + p[2 * c + 1] : p[c];
    }
  return g;
}

// ---- NumPy .npy --------------------------------------------------------------------------------

// the value of 'key' in the header's dict literal, up to (not including) the next top-level comma
std::string npy_field(const std::string& header, const std::string& key) {
  size_t k = header.find("'" + key + "'");
  if (k == std::string::npos) bad(cat("a .npy header without '", key, "'"));
  size_t colon = header.find(':', k);
  if (colon == std::string::npos) bad("a malformed .npy header");
  size_t end = colon + 1;
  int depth = 0;
  for (; end < header.size(); ++end) {
    char ch = header[end];
    if (ch == '(') ++depth;
    if (ch == ')') --depth;
    if ((ch == ',' && depth == 0) || ch == '}') break;
  }
  std::string v = header.substr(colon + 1, end - colon - 1);
  size_t a = v.find_first_not_of(" \t"), b = v.find_last_not_of(" \t");
  return a == std::string::npos ? "" : v.substr(a, b - a + 1);
}

HeightGrid read_npy(const std::string& bytes) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0)
    bad("not a .npy array (the file does not start with \\x93NUMPY)");
  const auto* u = reinterpret_cast<const unsigned char*>(bytes.data());
  const int major = u[6];
  size_t len = 0, start = 0;
  if (major == 1) {
    len = u[8] | (u[9] << 8), start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) bad("a truncated .npy header");
    len = u[8] | (u[9] << 8) | (static_cast<size_t>(u[10]) << 16) | (static_cast<size_t>(u[11]) << 24), start = 12;
  } else {
    bad(cat(".npy format version ", major, " (this ussr reads 1 to 3)"));
  }
  if (start + len > bytes.size()) bad("a truncated .npy header");
  const std::string header = bytes.substr(start, len);
  std::string descr = npy_field(header, "descr");
  if (descr.size() < 4 || (descr.front() != '\'' && descr.front() != '"'))
    bad(cat("a .npy dtype ", descr, " that is not a simple type"));
  descr = descr.substr(1, descr.size() - 2);
  const char order = descr[0], kind = descr[1];
  const int size = std::atoi(descr.c_str() + 2);
  const bool known = (kind == 'f' && (size == 4 || size == 8)) ||
                     ((kind == 'i' || kind == 'u') && (size == 1 || size == 2 || size == 4 || size == 8));
  if (!known || descr.size() != 3) bad(cat("a .npy array of dtype '", descr, "'; heights must be floats or integers"));
  if (order == '>' && size > 1) bad(cat("a big-endian .npy array ('", descr, "'); save it little-endian"));
  const std::string fortran = npy_field(header, "fortran_order");
  if (fortran != "True" && fortran != "False") bad("a .npy header whose fortran_order is not True or False");
  std::string shape = npy_field(header, "shape");
  if (shape.size() < 2 || shape.front() != '(' || shape.back() != ')')
    bad(cat("a .npy shape ", shape, " that is not a tuple"));
  std::vector<long long> dims;
  std::istringstream in(shape.substr(1, shape.size() - 2));
  for (std::string part; std::getline(in, part, ',');) {
    if (part.find_first_not_of(" \t") == std::string::npos) continue;
    char* end = nullptr;
    long long d = std::strtoll(part.c_str(), &end, 10);
    if (*end != '\0' && std::string(end).find_first_not_of(" \t") != std::string::npos)
      bad(cat("a .npy shape ", shape));
    dims.push_back(d);
  }
  if (dims.size() != 2) bad(cat("a .npy array of shape ", shape, "; a height field needs a 2-D array (rows, columns)"));
  check_grid(dims[0], dims[1]);
  const size_t rows = static_cast<size_t>(dims[0]), cols = static_cast<size_t>(dims[1]);
  const size_t data = start + len, need = rows * cols * static_cast<size_t>(size);
  if (bytes.size() != data + need)
    bad(cat("a .npy file of ", bytes.size() - data, " data bytes, its shape ", shape, " needs ", need));
  HeightGrid g;
  g.rows = static_cast<int>(rows), g.cols = static_cast<int>(cols);
  g.values.resize(rows * cols);
  for (size_t r = 0; r < rows; ++r)
    for (size_t c = 0; c < cols; ++c) {
      const size_t i = fortran == "True" ? c * rows + r : r * cols + c;
      const unsigned char* p = u + data + i * static_cast<size_t>(size);
      std::uint64_t bits = 0;
      for (int b = size - 1; b >= 0; --b) bits = (bits << 8) | p[b];  // little-endian
      double v = 0;
      if (kind == 'f' && size == 4) {
        float f;
        std::uint32_t b32 = static_cast<std::uint32_t>(bits);
        std::memcpy(&f, &b32, 4);
        v = f;
      } else if (kind == 'f') {
        std::memcpy(&v, &bits, 8);
      } else if (kind == 'u') {
        v = static_cast<double>(bits);
      } else {
        // sign-extend a size-byte integer
        const int shift = 64 - 8 * size;
        v = static_cast<double>(static_cast<std::int64_t>(bits << shift) >> shift);
      }
      if (!std::isfinite(v)) bad(cat("value at row ", r, ", column ", c, " is not finite (", v, ")"));
      g.values[r * cols + c] = v;
    }
  return g;
}

}  // namespace

HeightGrid parse_height_rows(const std::string& text, bool csv) {
  HeightGrid g;
  int first = 0;  // line (csv) or row where the first row was
  int line = 0, row = 0;
  std::istringstream lines(text);
  for (std::string l; std::getline(lines, l);) {
    ++line;
    std::vector<std::string> pieces;
    if (csv) {
      pieces.push_back(l);
    } else {
      std::istringstream parts(l);
      for (std::string p; std::getline(parts, p, ';');) pieces.push_back(p);
    }
    for (std::string piece : pieces) {
      for (char& ch : piece)
        if (ch == ',' || ch == ';' || ch == '\t' || ch == '\r') ch = ' ';
      size_t a = piece.find_first_not_of(' ');
      if (a == std::string::npos || (csv && piece[a] == '#')) continue;
      ++row;
      const std::string where = csv ? cat("line ", line) : cat("row ", row);
      std::istringstream in(piece);
      int n = 0;
      for (std::string tok; in >> tok; ++n) {
        double v = 0;
        if (!to_number(tok, v)) bad(cat(where, ": expected a number, got '", tok, "'"));
        g.values.push_back(v);
      }
      if (g.rows == 0) {
        g.cols = n, first = csv ? line : row;
      } else if (n != g.cols) {
        bad(cat(where, " has ", n, " values, ", csv ? "line " : "row ", first, " has ", g.cols));
      }
      ++g.rows;
      // stop reading as soon as the grid is too large
      if (g.cols > kMaxHeightfieldSide || g.rows > kMaxHeightfieldSide ||
          static_cast<long long>(g.rows) * g.cols > kMaxHeightfieldSamples)
        bad(cat(where, ": ", g.rows, " rows of ", g.cols, " values so far, more than a height field may have (at most ",
                kMaxHeightfieldSide, " along a side and ", kMaxHeightfieldSamples, " in all)"));
    }
  }
  check_grid(g.rows, g.cols);
  return g;
}

HeightGrid read_height_file(const std::string& path) {
  std::string lower;
  for (char ch : path) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  auto ends = [&](const char* ext) {
    size_t n = std::strlen(ext);
    return lower.size() >= n && lower.compare(lower.size() - n, n, ext) == 0;
  };
  if (!ends(".png") && !ends(".npy") && !ends(".csv"))
    bad("unknown kind of file: a height field is read from a .png, .npy or .csv file");
  std::string bytes;
  try {
    bytes = read_file(path);
  } catch (const DescriptionError& e) {
    bad(e.reason());
  }
  if (ends(".png")) return read_png(bytes);
  if (ends(".npy")) return read_npy(bytes);
  return parse_height_rows(bytes, true);
}

}  // namespace ussr
