// keeler/io/checkpoint.hpp — checkpoints: named arrays of doubles written
// together, so that a long run can stop at any moment and go on later.
//
// Format: a directory holding generations gen<N>/ (one .npy file per array,
// <name>.npy, float64, C order) and a file `current` whose text is the N of
// the complete generation. A write puts every array into a fresh gen<N+1>/,
// then replaces `current` by an atomic rename, then deletes gen<N>/. A crash
// at any point leaves `current` naming a complete generation (the old or the
// new one); a half-written generation is never read and is overwritten by
// the next write. Doubles round-trip bit for bit (ids up to 2^53 are exact).
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/io/npy.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <system_error>

KEELER_NAMESPACE_BEGIN

/// The arrays of one checkpoint, by name (names are file stems: letters,
/// digits, '_' and '-').
struct checkpoint {
  std::map<std::string, npy_array<double>> arrays;

  /// The array called name; file_error naming the directory if absent.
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
    const double r[8] = {double(b.id(i)),  double(b.x()[i]),  double(b.y()[i]),  double(b.z()[i]),
                         double(b.vx()[i]), double(b.vy()[i]), double(b.vz()[i]), double(b.beta()[i])};
    for (std::size_t q = 0; q < 8; ++q) a.data[i * 8 + q] = r[q];
  }
  return a;
}

/// The batch from rows (id, x, y, z, vx, vy, vz, beta); file_error if the
/// shape is not (n, 8).
template <class T = double>
particle_batch<T> batch_from_rows(const npy_array<double>& a) {
  if (a.shape.size() != 2 || a.shape[1] != 8)
    throw file_error("particle rows: expected shape (n, 8) of (id, x, y, z, vx, vy, vz, beta)");
  particle_batch<T> b;
  b.reserve(a.shape[0]);
  for (std::size_t i = 0; i < a.shape[0]; ++i) {
    const double* r = &a.data[i * 8];
    b.push_back(typename particle_batch<T>::id_type(r[0]),
                cartesian_state<T>{{T(r[1]), T(r[2]), T(r[3])}, {T(r[4]), T(r[5]), T(r[6])}}, T(r[7]));
  }
  return b;
}

namespace detail {
inline std::optional<std::uint64_t> checkpoint_generation(const std::filesystem::path& dir) {
  std::ifstream in(dir / "current");
  std::uint64_t g = 0;
  if (!(in >> g)) return std::nullopt;
  return g;
}
inline std::filesystem::path checkpoint_gen_dir(const std::filesystem::path& dir, std::uint64_t g) {
  return dir / ("gen" + std::to_string(g));
}
}  // namespace detail

/// Writes c as the new checkpoint in dir (created if needed); see the header.
inline void write_checkpoint(const std::filesystem::path& dir, const checkpoint& c) {
  namespace fs = std::filesystem;
  for (const auto& [name, a] : c.arrays) {
    const bool ok = !name.empty() && name.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                                            "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
                                         std::string::npos;
    detail::require(ok, "write_checkpoint", "array name", name, "must be letters, digits, '_' or '-'");
  }
  fs::create_directories(dir);
  const auto old = detail::checkpoint_generation(dir);
  const std::uint64_t g = old ? *old + 1 : 1;
  const fs::path gd = detail::checkpoint_gen_dir(dir, g);
  fs::remove_all(gd);  // a half-written generation from an earlier crash
  fs::create_directories(gd);
  for (const auto& [name, a] : c.arrays) write_npy((gd / (name + ".npy")).string(), a.data, a.shape);
  {
    std::ofstream out(dir / "current.tmp", std::ios::trunc);
    out << g << "\n";
    out.flush();
    if (!out) throw file_error("checkpoint '" + dir.string() + "': cannot write current.tmp");
  }
  fs::rename(dir / "current.tmp", dir / "current");  // the commit
  if (old) {
    std::error_code ec;
    fs::remove_all(detail::checkpoint_gen_dir(dir, *old), ec);  // best effort
  }
}

/// The checkpoint in dir, or nothing if dir holds none.
inline std::optional<checkpoint> read_checkpoint(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const auto g = detail::checkpoint_generation(dir);
  if (!g) return std::nullopt;
  const fs::path gd = detail::checkpoint_gen_dir(dir, *g);
  if (!fs::is_directory(gd))
    throw file_error("checkpoint '" + dir.string() + "': 'current' names generation " + std::to_string(*g) +
                     ", which is missing");
  checkpoint c;
  for (const auto& e : fs::directory_iterator(gd))
    if (e.path().extension() == ".npy") c.arrays[e.path().stem().string()] = read_npy<double>(e.path().string());
  return c;
}

KEELER_NAMESPACE_END
