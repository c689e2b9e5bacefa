// keeler/io/npy.hpp — NumPy .npy files: write and read little-endian float64
// and int64 arrays of any shape in C order.
//
// Format (NumPy NEP 1, "A simple file format for NumPy arrays"): the magic
// "\x93NUMPY", a major and minor version byte, a little-endian header length
// (2 bytes for version 1.0, 4 for 2.0 and 3.0), then an ASCII Python dict
// literal {'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }
// padded with spaces and a final newline so the data starts at a multiple of
// 64 bytes, then the raw data. keeler writes version 1.0 and reads 1.0-3.0.
//
// The reader trusts nothing in a file before checking it against the file's
// size: the header length must fit in the file (and in 16 MiB), the header
// must be the dict literal with exactly the keys descr, fortran_order and
// shape and end in a newline, the shape's product must not overflow, and the
// data must be exactly the bytes the shape promises. Only then is memory for
// the data allocated, so a hostile or damaged file costs at most its own
// size. Every refusal is a keeler::file_error naming the file and what is
// wrong (tests/io/npy.test.cpp tries every truncation and the rest;
// tests/fuzz/ runs a fuzzer on the parser).
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/io/replace_file.hpp>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// An array read from a .npy file: its shape and its data in C order.
template <class T>
struct npy_array {
  std::vector<std::size_t> shape;
  std::vector<T> data;
  std::size_t size() const noexcept { return data.size(); }
};

namespace detail {

static_assert(std::endian::native == std::endian::little, "keeler's .npy I/O assumes a little-endian machine");

template <class T>
constexpr const char* npy_descr() {
  if constexpr (std::is_same_v<T, double>)
    return "<f8";
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return "<i8";
  else
    static_assert(sizeof(T) == 0, "npy: only double and std::int64_t are supported");
}

[[noreturn]] inline void npy_fail(const std::string& path, const std::string& why) {
  throw file_error("npy file '" + path + "': " + why);
}

inline std::size_t npy_product(const std::vector<std::size_t>& shape) {
  std::size_t n = 1;
  for (auto s : shape) n *= s;
  return n;
}

/// The largest header keeler reads (NumPy writes < 1 KiB for any array).
inline constexpr std::size_t npy_max_header = std::size_t(16) << 20;

/// Where an array's data lies in a file, from its preamble and header.
struct npy_layout {
  std::vector<std::size_t> shape;
  std::size_t count = 0;   ///< elements
  std::size_t offset = 0;  ///< the data's first byte
};

/// The preamble's header length: `bytes` holds at least the first
/// min(file_size, 12) bytes of the file. Returns (preamble size, header length).
inline std::pair<std::size_t, std::size_t> npy_preamble(std::string_view bytes, std::uint64_t file_size,
                                                        const std::string& path) {
  if (file_size < 10 || bytes.size() < 10)
    npy_fail(path, "has " + std::to_string(file_size) + " bytes, shorter than the 10-byte preamble");
  if (std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0) npy_fail(path, "not a .npy file (bad magic)");
  const int major = static_cast<unsigned char>(bytes[6]), minor = static_cast<unsigned char>(bytes[7]);
  if ((major != 1 && major != 2 && major != 3) || minor != 0)
    npy_fail(path, "unsupported format version " + std::to_string(major) + "." + std::to_string(minor) +
                       " (reads 1.0, 2.0, 3.0)");
  std::size_t pre = 10, hlen = 0;
  if (major == 1) {
    hlen = std::size_t(static_cast<unsigned char>(bytes[8])) | std::size_t(static_cast<unsigned char>(bytes[9])) << 8;
  } else {
    pre = 12;
    if (file_size < 12 || bytes.size() < 12) npy_fail(path, "truncated in its 4-byte header length");
    for (int k = 3; k >= 0; --k) hlen = hlen << 8 | static_cast<unsigned char>(bytes[8 + std::size_t(k)]);
  }
  if (hlen > npy_max_header) npy_fail(path, "header length " + std::to_string(hlen) + " exceeds 16 MiB");
  if (pre + hlen > file_size)
    npy_fail(path, "header length " + std::to_string(hlen) + " runs past the end of the file (" +
                       std::to_string(file_size) + " bytes)");
  return {pre, hlen};
}

/// A reader of the header's dict literal, position i in h; every error
/// names the file and what was expected.
struct npy_header_reader {
  std::string_view h;
  const std::string& path;
  std::size_t i = 0;

  void skip() {
    while (i < h.size() && (h[i] == ' ' || h[i] == '\t' || h[i] == '\n')) ++i;
  }
  bool at(char c) const { return i < h.size() && h[i] == c; }
  void expect(char c, const char* what) {
    skip();
    if (!at(c)) npy_fail(path, std::string("malformed header: expected ") + what);
    ++i;
  }
  std::string quoted(const char* what) {
    skip();
    if (!at('\'') && !at('"')) npy_fail(path, std::string("malformed header: expected ") + what);
    const char q = h[i++];
    const std::size_t b = i;
    while (i < h.size() && h[i] != q) ++i;
    if (i >= h.size()) npy_fail(path, std::string("malformed header: unterminated ") + what);
    return std::string(h.substr(b, i++ - b));
  }
  // fortran_order's value: only False (C order) is read.
  void c_order() {
    if (h.substr(i, 5) == "False")
      i += 5;
    else if (h.substr(i, 4) == "True")
      npy_fail(path, "is Fortran-ordered; only C order is read");
    else
      npy_fail(path, "malformed header: fortran_order is not True or False");
  }
  // One dimension of the shape: a non-negative integer that fits.
  std::size_t dimension() {
    if (i >= h.size() || h[i] < '0' || h[i] > '9')
      npy_fail(path, "malformed shape: dimensions must be non-negative integers");
    std::size_t d = 0;
    while (i < h.size() && h[i] >= '0' && h[i] <= '9') {
      const std::size_t digit = std::size_t(h[i++] - '0');
      if (d > (std::numeric_limits<std::size_t>::max() - digit) / 10) npy_fail(path, "shape dimension overflows");
      d = d * 10 + digit;
    }
    return d;
  }
  // The shape tuple, "(" dims ")".
  std::vector<std::size_t> shape() {
    std::vector<std::size_t> out;
    expect('(', "'(' opening the shape");
    for (;;) {
      skip();
      if (at(')')) {
        ++i;
        return out;
      }
      out.push_back(dimension());
      skip();
      if (at(','))
        ++i;
      else if (!at(')'))
        npy_fail(path, "malformed shape: expected ',' or ')'");
    }
  }
};

/// The element count of a shape, refused if it or its bytes overflow.
template <class T>
std::size_t npy_element_count(const std::vector<std::size_t>& shape, const std::string& path) {
  std::size_t count = 1;
  for (const std::size_t d : shape) {
    if (d != 0 && count > std::numeric_limits<std::size_t>::max() / d)
      npy_fail(path, "shape's element count overflows");
    count *= d;
  }
  if (count > std::numeric_limits<std::size_t>::max() / sizeof(T)) npy_fail(path, "shape's byte count overflows");
  return count;
}

/// The layout from the header text (the dict literal), checked against T
/// and the file's size.
template <class T>
npy_layout npy_parse_header(std::string_view h, std::size_t offset, std::uint64_t file_size, const std::string& path) {
  if (h.empty() || h.back() != '\n') npy_fail(path, "header does not end in a newline");
  for (const char c : h)
    if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t')
      npy_fail(path, "header has a control character");
  npy_header_reader in{h, path};
  npy_layout out;
  out.offset = offset;
  bool have_descr = false, have_order = false, have_shape = false;
  in.expect('{', "'{'");
  for (;;) {
    in.skip();
    if (in.at('}')) {
      ++in.i;
      break;
    }
    const std::string key = in.quoted("a key");
    in.expect(':', "':'");
    in.skip();
    if (key == "descr") {
      if (have_descr) npy_fail(path, "header repeats 'descr'");
      const std::string d = in.quoted("the descr string");
      if (d != npy_descr<T>()) npy_fail(path, "holds dtype '" + d + "', expected '" + npy_descr<T>() + "'");
      have_descr = true;
    } else if (key == "fortran_order") {
      if (have_order) npy_fail(path, "header repeats 'fortran_order'");
      in.c_order();
      have_order = true;
    } else if (key == "shape") {
      if (have_shape) npy_fail(path, "header repeats 'shape'");
      out.shape = in.shape();
      have_shape = true;
    } else {
      npy_fail(path, "header has an unknown key '" + key + "'");
    }
    in.skip();
    if (in.at(',')) ++in.i;
  }
  in.skip();
  if (in.i != h.size()) npy_fail(path, "header has text after its closing '}'");
  if (!have_descr || !have_order || !have_shape)
    npy_fail(path, std::string("header has no '") +
                       (!have_descr   ? "descr"
                        : !have_order ? "fortran_order"
                                      : "shape") +
                       "'");
  out.count = npy_element_count<T>(out.shape, path);
  const std::uint64_t data_bytes = file_size - offset;
  if (std::uint64_t(out.count) * sizeof(T) != data_bytes)
    npy_fail(path, "the shape promises " + std::to_string(out.count) + " elements (" +
                       std::to_string(std::uint64_t(out.count) * sizeof(T)) + " bytes), the file holds " +
                       std::to_string(data_bytes) + " bytes of data");
  return out;
}

/// The layout of a file's bytes (prefix: at least its preamble and header).
template <class T>
npy_layout npy_layout_of(std::string_view prefix, std::uint64_t file_size, const std::string& path) {
  const auto [pre, hlen] = npy_preamble(prefix, file_size, path);
  if (prefix.size() < pre + hlen) npy_fail(path, "truncated header");
  return npy_parse_header<T>(prefix.substr(pre, hlen), pre + hlen, file_size, path);
}

}  // namespace detail

/// Writes data (C order, product of shape elements) to path as .npy v1.0,
/// through a temporary: on failure the old file stays (replace_file.hpp).
template <class T>
void write_npy(const std::string& path, const T* data, const std::vector<std::size_t>& shape) {
  std::string header = "{'descr': '";
  header += detail::npy_descr<T>();
  header += "', 'fortran_order': False, 'shape': (";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    header += std::to_string(shape[i]);
    if (shape.size() == 1 || i + 1 < shape.size()) header += ",";
    if (i + 1 < shape.size()) header += " ";
  }
  header += "), }";
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  replace_file(path, "npy file", [&](std::ostream& out) {
    const unsigned char magic[8] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
    out.write(reinterpret_cast<const char*>(magic), 8);
    const std::uint16_t len = std::uint16_t(header.size());
    out.write(reinterpret_cast<const char*>(&len), 2);
    out.write(header.data(), std::streamsize(header.size()));
    out.write(reinterpret_cast<const char*>(data), std::streamsize(detail::npy_product(shape) * sizeof(T)));
  });
}

/// Overload for a std::vector (shape given, or 1-D by default).
template <class T>
void write_npy(const std::string& path, const std::vector<T>& data, std::vector<std::size_t> shape = {}) {
  if (shape.empty()) shape = {data.size()};
  detail::require(detail::npy_product(shape) == data.size(), "write_npy", "data.size()", data.size(),
                  "must equal the product of the shape");
  write_npy(path, data.data(), shape);
}

/// Reads a .npy image held in memory (name is used in messages).
template <class T>
npy_array<T> read_npy_bytes(std::string_view bytes, const std::string& name = "<memory>") {
  const auto layout = detail::npy_layout_of<T>(bytes, bytes.size(), name);
  npy_array<T> out;
  out.shape = layout.shape;
  out.data.resize(layout.count);
  if (layout.count > 0) std::memcpy(out.data.data(), bytes.data() + layout.offset, layout.count * sizeof(T));
  return out;
}

/// Reads a .npy file of element type T (double or std::int64_t).
template <class T>
npy_array<T> read_npy(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) detail::npy_fail(path, "cannot open (" + ec.message() + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::npy_fail(path, "cannot open");
  std::string prefix(std::size_t(std::min<std::uint64_t>(size, 12)), '\0');
  if (!in.read(prefix.data(), std::streamsize(prefix.size()))) detail::npy_fail(path, "cannot read its preamble");
  const auto [pre, hlen] = detail::npy_preamble(prefix, size, path);  // hlen checked against the size
  prefix.resize(pre + hlen);  // the stream stands at byte min(size, 12); read the rest of the header
  if (pre + hlen > 12 && !in.read(prefix.data() + 12, std::streamsize(pre + hlen - 12)))
    detail::npy_fail(path, "truncated header");
  const auto layout = detail::npy_parse_header<T>(std::string_view(prefix).substr(pre, hlen), pre + hlen, size, path);
  npy_array<T> out;
  out.shape = layout.shape;
  out.data.resize(layout.count);  // bounded by the file's size, checked above
  in.seekg(std::streamoff(layout.offset));
  if (!in.read(reinterpret_cast<char*>(out.data.data()), std::streamsize(layout.count * sizeof(T))))
    detail::npy_fail(path, "truncated data");
  return out;
}

KEELER_NAMESPACE_END
