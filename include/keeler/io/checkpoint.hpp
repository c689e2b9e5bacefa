// keeler/io/checkpoint.hpp — checkpoints: named arrays of doubles written
// together, so that a long run can stop at any moment and go on later.
//
// Format (version 1): a directory holding generations gen<N>/ and a file
// `current` whose text is the N of the complete generation. A generation
// holds one .npy file per array (<name>.npy, float64, C order) and a
// `manifest`:
//     keeler checkpoint 1
//     <name> <bytes> <crc32 in hex>      (one line per array)
//     end <number of arrays>             (so a manifest cut at a line is caught)
// A write puts every array into a fresh gen<N+1>/, fsyncs each file, writes
// and fsyncs the manifest, fsyncs the generation's directory, writes
// `current.tmp`, fsyncs it, renames it to `current` (the commit), fsyncs the
// checkpoint directory, then deletes gen<N>/. So after a crash of the
// process or of the machine (a power cut: what fsync has returned for is on
// the disk, if the disk keeps its promise), `current` names a complete
// generation — the old one or the new one — and a half-written generation
// is never read (and is overwritten by the next write).
//
// A read checks everything against the manifest before using it: each
// listed file's size and CRC-32 (IEEE 802.3 polynomial; a CRC-32 detects
// every error burst of up to 32 bits, so every flipped byte), the format
// version, the generation named by `current`. A damaged or foreign
// checkpoint raises keeler::file_error naming the file and what is wrong;
// it is never read back as other numbers. Doubles round-trip bit for bit
// (ids up to 2^53 are exact).
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/io/npy.hpp>
#include <keeler/io/replace_file.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <unistd.h>
#endif

KEELER_NAMESPACE_BEGIN

/// The arrays of one checkpoint, by name (names are file stems: letters,
/// digits, '_' and '-').
struct checkpoint {
  std::map<std::string, npy_array<double>> arrays;

  /// The array called name; file_error if absent.
  const npy_array<double>& at(const std::string& name) const {
    const auto it = arrays.find(name);
    if (it == arrays.end()) throw file_error("checkpoint: no array '" + name + "'");
    return it->second;
  }
};

/// A batch as rows (id, x, y, z, vx, vy, vz, beta) of doubles (ids up to
/// 2^53 exact), the layout of keeler's particle files and checkpoints.
template <class T>
npy_array<double> batch_rows(const particle_batch<T>& b) {
  npy_array<double> a;
  a.shape = {b.size(), 8};
  a.data.resize(b.size() * 8);
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double r[8] = {double(b.id(i)),   double(b.x()[i]),  double(b.y()[i]),  double(b.z()[i]),
                         double(b.vx()[i]), double(b.vy()[i]), double(b.vz()[i]), double(b.beta()[i])};
    for (std::size_t q = 0; q < 8; ++q) a.data[i * 8 + q] = r[q];
  }
  return a;
}

/// The batch from rows (id, x, y, z, vx, vy, vz, beta); file_error if the
/// shape is not (n, 8) or a row is not a valid particle.
template <class T = double>
particle_batch<T> batch_from_rows(const npy_array<double>& a) {
  if (a.shape.size() != 2 || a.shape[1] != 8)
    throw file_error("particle rows: expected shape (n, 8) of (id, x, y, z, vx, vy, vz, beta)");
  particle_batch<T> b;
  b.reserve(a.shape[0]);
  for (std::size_t i = 0; i < a.shape[0]; ++i) {
    const double* r = &a.data[i * 8];
    try {
      b.push_back(typename particle_batch<T>::id_type(r[0]),
                  cartesian_state<T>{{T(r[1]), T(r[2]), T(r[3])}, {T(r[4]), T(r[5]), T(r[6])}}, T(r[7]));
    } catch (const invalid_input& e) {
      throw file_error("particle rows: row " + std::to_string(i) + ": " + e.what());
    }
  }
  return b;
}

namespace detail {

inline constexpr int checkpoint_version = 1;

/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320; CRC-32("123456789")
/// = 0xCBF43926), continued from `crc` (0 to start).
inline std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xffu] ^ (crc >> 8);
  return ~crc;
}

[[noreturn]] inline void checkpoint_fail(const std::filesystem::path& dir, const std::string& why) {
  throw file_error("checkpoint '" + dir.string() + "': " + why);
}

/// Flushes a file's or a directory's contents to the disk (fsync).
inline void sync_path(const std::filesystem::path& p, bool directory) {
#if defined(__unix__) || defined(__APPLE__)
  const int fd = ::open(p.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) throw file_error("checkpoint: cannot open '" + p.string() + "' to sync it to the disk");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw file_error("checkpoint: fsync of '" + p.string() + "' failed");
#else
  (void)p, (void)directory;
#endif
}

/// A whole file's bytes (file_error if it cannot be read).
inline std::string file_bytes(const std::filesystem::path& p, const std::filesystem::path& dir) {
  std::ifstream in(p, std::ios::binary);
  if (!in) checkpoint_fail(dir, "cannot read '" + p.filename().string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline bool checkpoint_name_ok(std::string_view name) {
  return !name.empty() && name.size() <= 128 &&
         name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
             std::string_view::npos;
}

/// One manifest line: an array, its file's size and CRC-32.
struct manifest_entry {
  std::string name;
  std::uint64_t bytes = 0;
  std::uint32_t crc = 0;
};

/// The manifest's entries from its text (dir for messages).
inline std::vector<manifest_entry> parse_manifest(std::string_view text, const std::filesystem::path& dir) {
  std::vector<manifest_entry> out;
  std::size_t pos = 0, line = 0;
  bool ended = false;
  while (pos < text.size()) {
    if (ended) checkpoint_fail(dir, "manifest has lines after its end line");
    std::size_t e = text.find('\n', pos);
    if (e == std::string_view::npos) checkpoint_fail(dir, "manifest does not end in a newline");
    const std::string_view l = text.substr(pos, e - pos);
    pos = e + 1;
    ++line;
    if (line == 1) {
      const std::string_view head = "keeler checkpoint ";
      if (l.substr(0, head.size()) != head) checkpoint_fail(dir, "manifest is not a keeler checkpoint's");
      if (l.substr(head.size()) != std::to_string(checkpoint_version))
        checkpoint_fail(dir, "format version '" + std::string(l.substr(head.size(), 16)) + "', this keeler reads " +
                                 std::to_string(checkpoint_version));
      continue;
    }
    if (l.substr(0, 4) == "end ") {
      if (l.substr(4) != std::to_string(out.size()))
        checkpoint_fail(dir, "manifest's end line says " + std::string(l.substr(4, 20)) + " arrays, it lists " +
                                 std::to_string(out.size()));
      ended = true;
      continue;
    }
    const auto s1 = l.find(' '), s2 = l.find(' ', s1 == std::string_view::npos ? s1 : s1 + 1);
    if (s1 == std::string_view::npos || s2 == std::string_view::npos || l.find(' ', s2 + 1) != std::string_view::npos)
      checkpoint_fail(dir, "manifest line " + std::to_string(line) + " is not '<name> <bytes> <crc32>'");
    manifest_entry m;
    m.name = std::string(l.substr(0, s1));
    const std::string_view bytes = l.substr(s1 + 1, s2 - s1 - 1), crc = l.substr(s2 + 1);
    if (!checkpoint_name_ok(m.name))
      checkpoint_fail(dir, "manifest line " + std::to_string(line) + " has a bad array name");
    auto digits = [](std::string_view v, int base, std::uint64_t limit, std::uint64_t& x) {
      if (v.empty() || v.size() > 20) return false;
      x = 0;
      for (const char c : v) {
        int d = c >= '0' && c <= '9' ? c - '0' : base == 16 && c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
        if (d < 0) return false;
        if (x > (limit - std::uint64_t(d)) / std::uint64_t(base)) return false;
        x = x * std::uint64_t(base) + std::uint64_t(d);
      }
      return true;
    };
    std::uint64_t c = 0;
    if (!digits(bytes, 10, std::uint64_t(-1), m.bytes) || !digits(crc, 16, 0xffffffffu, c) || crc.size() != 8)
      checkpoint_fail(dir, "manifest line " + std::to_string(line) + " has a bad size or checksum");
    m.crc = std::uint32_t(c);
    for (const auto& o : out)
      if (o.name == m.name) checkpoint_fail(dir, "manifest lists '" + m.name + "' twice");
    out.push_back(std::move(m));
  }
  if (line == 0) checkpoint_fail(dir, "manifest is empty");
  if (!ended) checkpoint_fail(dir, "manifest has no end line (truncated)");
  return out;
}

/// The generation named by `current` (nothing if there is no `current`).
inline std::optional<std::uint64_t> checkpoint_generation(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::exists(dir / "current", ec)) return std::nullopt;
  const std::string s = file_bytes(dir / "current", dir);
  if (s.size() < 2 || s.size() > 21 || s.back() != '\n') checkpoint_fail(dir, "'current' is damaged");
  std::uint64_t g = 0;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') checkpoint_fail(dir, "'current' is damaged");
    g = g * 10 + std::uint64_t(s[i] - '0');
  }
  return g;
}
inline std::filesystem::path checkpoint_gen_dir(const std::filesystem::path& dir, std::uint64_t g) {
  return dir / ("gen" + std::to_string(g));
}

}  // namespace detail

/// Writes c as the new checkpoint in dir (created if needed); see the header.
inline void write_checkpoint(const std::filesystem::path& dir, const checkpoint& c) {
  namespace fs = std::filesystem;
  for (const auto& [name, a] : c.arrays)
    detail::require(detail::checkpoint_name_ok(name), "write_checkpoint", "array name", name,
                    "must be 1-128 letters, digits, '_' or '-'");
  make_writable_directory(dir, "checkpoint");
  std::optional<std::uint64_t> old;
  try {
    old = detail::checkpoint_generation(dir);
  } catch (const file_error&) {
    old = std::nullopt;  // a damaged `current`: start a fresh generation
  }
  const std::uint64_t g = old ? *old + 1 : 1;
  const fs::path gd = detail::checkpoint_gen_dir(dir, g);
  std::error_code ec;
  fs::remove_all(gd, ec);  // a half-written generation from an earlier crash
  fs::create_directories(gd, ec);
  if (ec) detail::checkpoint_fail(dir, "cannot create '" + gd.string() + "' (" + ec.message() + ")");
  std::string manifest = "keeler checkpoint " + std::to_string(detail::checkpoint_version) + "\n";
  for (const auto& [name, a] : c.arrays) {
    const fs::path f = gd / (name + ".npy");
    write_npy(f.string(), a.data, a.shape);
    detail::sync_path(f, false);
    const std::string bytes = detail::file_bytes(f, dir);  // what is on the disk, as the reader will see it
    char crc[9];
    std::snprintf(crc, sizeof crc, "%08x", unsigned(detail::crc32(bytes.data(), bytes.size())));
    manifest += name + " " + std::to_string(bytes.size()) + " " + crc + "\n";
  }
  manifest += "end " + std::to_string(c.arrays.size()) + "\n";
  {
    std::ofstream out(gd / "manifest", std::ios::binary | std::ios::trunc);
    out << manifest;
    out.flush();
    if (!out) detail::checkpoint_fail(dir, "cannot write the manifest (disk full?)");
  }
  detail::sync_path(gd / "manifest", false);
  detail::sync_path(gd, true);
  {
    std::ofstream out(dir / "current.tmp", std::ios::trunc);
    out << g << "\n";
    out.flush();
    if (!out) detail::checkpoint_fail(dir, "cannot write current.tmp (disk full?)");
  }
  detail::sync_path(dir / "current.tmp", false);
  fs::rename(dir / "current.tmp", dir / "current", ec);  // the commit
  if (ec) detail::checkpoint_fail(dir, "cannot rename current.tmp to current (" + ec.message() + ")");
  detail::sync_path(dir, true);
  if (old && *old != g) {
    fs::remove_all(detail::checkpoint_gen_dir(dir, *old), ec);  // best effort
  }
}

/// The checkpoint in dir, or nothing if dir holds none; file_error if it is
/// damaged, half written or not keeler's (see the header).
inline std::optional<checkpoint> read_checkpoint(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const auto g = detail::checkpoint_generation(dir);
  if (!g) return std::nullopt;
  const fs::path gd = detail::checkpoint_gen_dir(dir, *g);
  if (!fs::is_directory(gd))
    detail::checkpoint_fail(dir, "'current' names generation " + std::to_string(*g) + ", which is missing");
  if (!fs::exists(gd / "manifest"))
    detail::checkpoint_fail(
        dir, "generation " + std::to_string(*g) + " has no manifest (not a keeler checkpoint, or damaged)");
  const auto entries = detail::parse_manifest(detail::file_bytes(gd / "manifest", dir), dir);
  checkpoint c;
  for (const auto& e : entries) {
    const fs::path f = gd / (e.name + ".npy");
    std::error_code ec;
    const auto size = fs::file_size(f, ec);
    if (ec) detail::checkpoint_fail(dir, "'" + e.name + ".npy' listed in the manifest is missing");
    if (size != e.bytes)
      detail::checkpoint_fail(dir, "'" + e.name + ".npy' has " + std::to_string(size) + " bytes, the manifest says " +
                                       std::to_string(e.bytes) + " (truncated or damaged)");
    const std::string bytes = detail::file_bytes(f, dir);
    if (detail::crc32(bytes.data(), bytes.size()) != e.crc)
      detail::checkpoint_fail(dir, "'" + e.name + ".npy' fails its checksum (damaged)");
    c.arrays[e.name] = read_npy_bytes<double>(bytes, (gd / (e.name + ".npy")).string());
  }
  return c;
}

KEELER_NAMESPACE_END
