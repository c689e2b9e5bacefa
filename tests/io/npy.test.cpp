#include <keeler/io/npy.hpp>

#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace {
std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("keeler_test_" + name)).string();
}

// A .npy image: magic, version, header length (2 or 4 bytes), header, data.
std::string npy_image(int major, int minor, const std::string& header, std::size_t data_bytes,
                      std::int64_t hlen_field = -1) {
  std::string b = "\x93NUMPY";
  b += char(major), b += char(minor);
  const std::uint64_t h = hlen_field >= 0 ? std::uint64_t(hlen_field) : header.size();
  for (int k = 0; k < (major == 1 ? 2 : 4); ++k) b += char((h >> (8 * k)) & 0xff);
  b += header;
  b.append(data_bytes, '\x01');
  return b;
}
std::string header_for(const std::string& dict) {
  std::string h = dict;
  h.append((64 - (10 + h.size() + 1) % 64) % 64, ' ');
  return h + "\n";
}
const std::string good_dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (3, 2), }";

// The file's bytes, refused by both the in-memory and the file reader with
// a file_error whose message contains `why`; returns 1 (files tried).
int refused(const std::string& bytes, const std::string& why) {
  INFO("case: " << why);
  CHECK_THROWS_WITH(keeler::read_npy_bytes<double>(bytes, "x.npy"), Catch::Contains(why));
  const auto path = temp_path("hostile.npy");
  { std::ofstream(path, std::ios::binary) << bytes; }
  CHECK_THROWS_AS(keeler::read_npy<double>(path), keeler::file_error);
  CHECK_THROWS_WITH(keeler::read_npy<double>(path), Catch::Contains(why));
  return 1;
}
}  // namespace

TEST_CASE(".npy files read back bitwise, any shape", "[npy]") {
  std::vector<double> d{0.1, -2.5e-300, std::numeric_limits<double>::infinity(), 3.0, 1e308, -0.0};
  const auto path = temp_path("a.npy");
  keeler::write_npy(path, d, {2, 3});
  const auto back = keeler::read_npy<double>(path);
  REQUIRE(back.shape == std::vector<std::size_t>{2, 3});
  REQUIRE(back.data.size() == d.size());
  for (std::size_t i = 0; i < d.size(); ++i) CHECK(std::memcmp(&back.data[i], &d[i], 8) == 0);
  // 1-D int64 and a scalar-like 3-D shape.
  std::vector<std::int64_t> ids{1, -2, 1LL << 60};
  keeler::write_npy(temp_path("i.npy"), ids);
  const auto bi = keeler::read_npy<std::int64_t>(temp_path("i.npy"));
  CHECK(bi.shape == std::vector<std::size_t>{3});
  CHECK(bi.data == ids);
  keeler::write_npy(temp_path("c.npy"), std::vector<double>{1, 2, 3, 4}, {1, 2, 2});
  CHECK(keeler::read_npy<double>(temp_path("c.npy")).shape == std::vector<std::size_t>{1, 2, 2});
  // The header is padded so the data starts at a multiple of 64 bytes.
  CHECK(std::filesystem::file_size(path) % 64 == (6 * 8) % 64);
}

TEST_CASE("files that are not what they claim raise file_error", "[npy]") {
  const auto bad = temp_path("bad.npy");
  { std::ofstream(bad) << "not a numpy file at all"; }
  CHECK_THROWS_WITH(keeler::read_npy<double>(bad), Catch::Contains("bad magic"));
  keeler::write_npy(temp_path("f.npy"), std::vector<double>{1, 2, 3});
  CHECK_THROWS_WITH(keeler::read_npy<std::int64_t>(temp_path("f.npy")),
                    Catch::Contains("holds dtype '<f8', expected '<i8'"));
  // Truncate the data.
  const auto full = temp_path("f.npy"), cut = temp_path("cut.npy");
  std::filesystem::copy_file(full, cut, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(cut, std::filesystem::file_size(full) - 4);
  CHECK_THROWS_WITH(keeler::read_npy<double>(cut),
                    Catch::Contains("the shape promises 3 elements (24 bytes), the file holds 20 bytes"));
  CHECK_THROWS_AS(keeler::read_npy<double>(temp_path("does_not_exist.npy")), keeler::file_error);
}

TEST_CASE("numpy reads our files with the right shape and values", "[npy][python]") {
  if (std::system("/usr/bin/python3 -c 'import numpy' > /dev/null 2>&1") != 0) {
    WARN("skipped: /usr/bin/python3 with numpy is not available");
    return;
  }
  const auto path = temp_path("py.npy");
  std::vector<double> d(24);
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = 0.5 * double(i) - 3;
  keeler::write_npy(path, d, {2, 3, 4});
  const std::string cmd = "/usr/bin/python3 -c \"import numpy as np; a = np.load('" + path +
                          "'); import sys; sys.exit(0 if a.shape == (2, 3, 4) and a.dtype == np.float64 "
                          "and a[1, 2, 3] == 0.5 * 23 - 3 and a.flags['C_CONTIGUOUS'] else 1)\"";
  CHECK(std::system(cmd.c_str()) == 0);
  // And we read what numpy writes (version 1.0 header, its own padding).
  const auto from_np = temp_path("np.npy");
  const std::string w = "/usr/bin/python3 -c \"import numpy as np; np.save('" + from_np +
                        "', np.arange(6, dtype=np.int64).reshape(3, 2))\"";
  REQUIRE(std::system(w.c_str()) == 0);
  const auto back = keeler::read_npy<std::int64_t>(from_np);
  CHECK(back.shape == std::vector<std::size_t>{3, 2});
  CHECK(back.data == std::vector<std::int64_t>{0, 1, 2, 3, 4, 5});
}

TEST_CASE("hostile .npy files are refused with a file_error, never a crash or a huge allocation", "[npy]") {
  int tried = 0;
  const std::string good = npy_image(1, 0, header_for(good_dict), 48);
  REQUIRE(keeler::read_npy_bytes<double>(good).shape == std::vector<std::size_t>{3, 2});
  // Every truncation of a valid file.
  for (std::size_t n = 0; n < good.size(); ++n) {
    INFO("truncated to " << n << " bytes");
    CHECK_THROWS_AS(keeler::read_npy_bytes<double>(good.substr(0, n)), keeler::file_error);
    ++tried;
  }
  {  // ... and as files, a few of them, through the file reader
    for (const std::size_t n : {std::size_t(0), std::size_t(9), std::size_t(11), std::size_t(70), good.size() - 1}) {
      const auto path = temp_path("trunc.npy");
      { std::ofstream(path, std::ios::binary) << good.substr(0, n); }
      CHECK_THROWS_AS(keeler::read_npy<double>(path), keeler::file_error);
      ++tried;
    }
  }
  // A byte too many.
  tried += refused(good + "x", "holds 49 bytes of data");
  // Magic and versions.
  std::string m = good;
  m[1] = 'M';
  tried += refused(m, "bad magic");
  tried += refused(npy_image(0, 0, header_for(good_dict), 48), "unsupported format version 0.0");
  tried += refused(npy_image(1, 1, header_for(good_dict), 48), "unsupported format version 1.1");
  tried += refused(npy_image(4, 0, header_for(good_dict), 48), "unsupported format version 4.0");
  tried += refused(npy_image(255, 0, header_for(good_dict), 48), "unsupported format version 255.0");
  // Header lengths: past the end of the file; 4 GB in a version-2 field
  // (refused before anything is allocated); above the 16 MiB cap.
  tried += refused(npy_image(1, 0, header_for(good_dict), 0, 60000), "runs past the end of the file");
  tried += refused(npy_image(2, 0, header_for(good_dict), 48, 0xffffffffLL), "exceeds 16 MiB");
  tried += refused(npy_image(2, 0, header_for(good_dict), 48, 5000000), "runs past the end of the file");
  // Shapes: more elements than the file holds (10^12 with three elements),
  // a product that overflows size_t (2^32 x 2^32), a negative dimension, a
  // dimension that overflows, garbage.
  auto with_shape = [](const std::string& shape) {
    return header_for("{'descr': '<f8', 'fortran_order': False, 'shape': " + shape + ", }");
  };
  tried += refused(npy_image(1, 0, with_shape("(1000000000000,)"), 24), "promises 1000000000000 elements");
  tried += refused(npy_image(1, 0, with_shape("(4294967296, 4294967296)"), 0), "element count overflows");
  tried += refused(npy_image(1, 0, with_shape("(-1,)"), 0), "non-negative integers");
  tried += refused(npy_image(1, 0, with_shape("(99999999999999999999999,)"), 0), "dimension overflows");
  tried += refused(npy_image(1, 0, with_shape("(3, x)"), 48), "non-negative integers");
  tried += refused(npy_image(1, 0, with_shape("(3 2)"), 48), "expected ',' or ')'");
  tried += refused(npy_image(1, 0, with_shape("3, 2"), 48), "'(' opening the shape");
  // dtypes, order, keys, terminator, the dict itself.
  for (const char* d : {"<f4", ">f8", "<i8", "|b1", "<c16", "O"})
    tried += refused(
        npy_image(1, 0, header_for(std::string("{'descr': '") + d + "', 'fortran_order': False, 'shape': (3, 2), }"),
                  48),
        std::string("holds dtype '") + d + "'");
  tried += refused(npy_image(1, 0, header_for("{'descr': '<f8', 'fortran_order': True, 'shape': (3, 2), }"), 48),
                   "Fortran-ordered");
  tried += refused(npy_image(1, 0, header_for("{'descr': '<f8', 'fortran_order': Maybe, 'shape': (3, 2), }"), 48),
                   "not True or False");
  tried += refused(npy_image(1, 0, header_for("{'descr': '<f8', 'shape': (3, 2), }"), 48), "no 'fortran_order'");
  tried += refused(npy_image(1, 0, header_for("{'descr': '<f8', 'fortran_order': False, }"), 48), "no 'shape'");
  tried += refused(
      npy_image(1, 0, header_for("{'descr': '<f8', 'descr': '<f8', 'fortran_order': False, 'shape': (3, 2), }"), 48),
      "repeats 'descr'");
  tried +=
      refused(npy_image(1, 0, header_for("{'descr': '<f8', 'fortran_order': False, 'shape': (3, 2), 'extra': 1}"), 48),
              "unknown key 'extra'");
  tried += refused(npy_image(1, 0, header_for("['descr', '<f8']"), 48), "expected '{'");
  tried += refused(npy_image(1, 0, header_for(good_dict + " junk"), 48), "text after its closing");
  tried += refused(npy_image(1, 0, header_for("{'descr: '<f8', 'fortran_order': False, 'shape': (3, 2)}"), 48),
                   "malformed header");
  std::string no_newline = header_for(good_dict);
  no_newline.back() = ' ';
  tried += refused(npy_image(1, 0, no_newline, 48), "does not end in a newline");
  std::string control = header_for(good_dict);
  control[20] = '\x07';
  tried += refused(npy_image(1, 0, control, 48), "control character");
  // Every single byte of the preamble and header set to each of a few
  // values: refused or read as a valid array, never anything else.
  int survived = 0;
  const std::size_t hend = 10 + header_for(good_dict).size();
  for (std::size_t k = 0; k < hend; ++k)
    for (const char v : {'\0', '\xff', '(', ')', '9', ',', '\'', '\n'}) {
      std::string b = good;
      b[k] = v;
      ++tried;
      try {
        const auto a = keeler::read_npy_bytes<double>(b);
        CHECK(a.data.size() * 8 == good.size() - hend);  // a valid reading holds all the data
        ++survived;
      } catch (const keeler::file_error&) {
      }
    }
  INFO("hostile .npy files tried: " << tried << " (byte substitutions read as valid arrays: " << survived << ")");
}

TEST_CASE("numpy's own headers are read: version 2.0 and 3.0, scalar shape, no trailing comma", "[npy]") {
  CHECK(keeler::read_npy_bytes<double>(npy_image(2, 0, header_for(good_dict), 48)).data.size() == 6);
  CHECK(keeler::read_npy_bytes<double>(npy_image(3, 0, header_for(good_dict), 48)).data.size() == 6);
  const auto scalar = keeler::read_npy_bytes<double>(
      npy_image(1, 0, header_for("{'descr': '<f8', 'fortran_order': False, 'shape': ()}"), 8));
  CHECK(scalar.shape.empty());
  CHECK(scalar.data.size() == 1);
  const auto empty = keeler::read_npy_bytes<double>(
      npy_image(1, 0, header_for("{\"descr\": \"<f8\", \"shape\": (0, 5), \"fortran_order\": False}"), 0));
  CHECK(empty.shape == std::vector<std::size_t>{0, 5});
  CHECK(empty.data.empty());
}
