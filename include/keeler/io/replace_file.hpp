// keeler/io/replace_file.hpp — write a file so that a failure leaves the old
// one.
//
// replace_file(path, write) calls write(std::ostream&) on "<path>.tmp",
// flushes it, checks that every byte was written (a full disk, a file-size
// limit, an I/O error), and only then renames it over path: a reader sees
// the old file or the new one, never a truncated mix. On failure the
// temporary is removed and a keeler::file_error names the file and the
// reason; path is untouched. write_csv and write_npy write this way.
// make_writable_directory checks an output directory before a long run.
// (Renaming does not sync the data to the disk; checkpoint.hpp, which must
// survive a power cut, fsyncs as well.)
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>

#include <cerrno>
#include <concepts>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <system_error>
#include <utility>

KEELER_NAMESPACE_BEGIN

/// Writes path through write(std::ostream&) via a temporary and a rename;
/// what names the kind of file in messages ("csv file", "npy file", ...).
template <class Write>
  requires std::invocable<Write&, std::ostream&>
void replace_file(const std::string& path, const std::string& what, Write&& write) {
  namespace fs = std::filesystem;
  const std::string tmp = path + ".tmp";
  auto fail = [&](const std::string& why) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw file_error(what + " '" + path + "': " + why);
  };
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot open '" + tmp + "' for writing (" + std::strerror(errno) + ")");
    errno = 0;
    std::forward<Write>(write)(static_cast<std::ostream&>(out));
    out.flush();
    if (!out)
      fail(std::string("write failed (") + (errno ? std::strerror(errno) : "stream error") +
           "; disk full?); the previous file, if any, is unchanged");
    out.close();
    if (!out)
      fail(std::string("closing failed (") + std::strerror(errno) + "); the previous file, if any, is unchanged");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fail("cannot rename '" + tmp + "' over it (" + ec.message() + ")");
}

/// Creates directory dir and its parents if they do not exist, and checks
/// that a file can be created in it; file_error naming dir and the reason
/// otherwise (a path through a regular file, no permission, a read-only or
/// full file system), so that a long run fails at its start, not its end.
inline void make_writable_directory(const std::filesystem::path& dir, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw file_error(what + " '" + dir.string() + "': cannot create the directory (" + ec.message() + ")");
  if (!fs::is_directory(dir, ec)) throw file_error(what + " '" + dir.string() + "': exists and is not a directory");
  const fs::path probe = dir / ".keeler-write-test";
  {
    std::ofstream out(probe, std::ios::trunc);
    out << "keeler\n";
    out.flush();
    if (!out) {
      const std::string why = std::strerror(errno);
      out.close();
      fs::remove(probe, ec);
      throw file_error(what + " '" + dir.string() + "': cannot write a file in it (" + why + ")");
    }
  }
  fs::remove(probe, ec);
}

KEELER_NAMESPACE_END
