// keeler/io/csv.hpp — numeric tables as CSV with a header row.
//
// write_csv writes named columns of equal length (17 significant digits, so
// doubles round-trip); read_csv reads them back. The reader refuses, with a
// keeler::file_error naming the file, the line and what is wrong: a missing
// or empty header, empty or repeated column names, a row with another
// number of fields than the header, a field that is not a number (NaN and
// infinity, as write_csv writes them, are numbers), a line longer than
// 16 MiB (a binary file read as text). A file with a header and no rows is a
// table of no rows. Lines may end in "\r\n".
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/io/replace_file.hpp>

#include <charconv>
#include <cstddef>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// Named numeric columns.
struct csv_table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  /// The column called name; throws invalid_input if there is none.
  const std::vector<double>& column(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return columns[i];
    throw invalid_input("csv_table::column: no column named '" + name + "'");
  }
  std::size_t rows() const noexcept { return columns.empty() ? 0 : columns.front().size(); }
};

/// Writes the table to path (through a temporary: on failure the old file
/// stays; see replace_file.hpp).
inline void write_csv(const std::string& path, const csv_table& t) {
  detail::require(t.names.size() == t.columns.size(), "write_csv", "names.size()", t.names.size(),
                  "must equal columns.size()");
  const std::size_t rows = t.columns.empty() ? 0 : t.columns.front().size();
  for (const auto& c : t.columns)
    detail::require(c.size() == rows, "write_csv", "column length", c.size(), "must be the same for every column");
  replace_file(path, "csv file", [&](std::ostream& out) {
    for (std::size_t j = 0; j < t.names.size(); ++j) out << (j ? "," : "") << t.names[j];
    out << '\n';
    char buf[32];
    for (std::size_t i = 0; i < rows; ++i) {
      for (std::size_t j = 0; j < t.columns.size(); ++j) {
        const auto res = std::to_chars(buf, buf + sizeof buf, t.columns[j][i], std::chars_format::general, 17);
        out << (j ? "," : "") << std::string_view(buf, std::size_t(res.ptr - buf));
      }
      out << '\n';
    }
  });
}

namespace detail {

inline constexpr std::size_t csv_max_line = std::size_t(16) << 20;

/// The table from CSV text (name for messages).
inline csv_table parse_csv(std::string_view text, const std::string& name) {
  auto fail = [&](std::size_t line, const std::string& why) -> void {
    throw file_error("csv file '" + name + "': " + (line ? "line " + std::to_string(line) + ": " : std::string()) +
                     why);
  };
  auto split = [](std::string_view line) {
    std::vector<std::string_view> f;
    std::size_t b = 0;
    for (std::size_t k = 0; k <= line.size(); ++k)
      if (k == line.size() || line[k] == ',') f.push_back(line.substr(b, k - b)), b = k + 1;
    return f;
  };
  csv_table t;
  std::size_t pos = 0, lineno = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    std::size_t e = text.find('\n', pos);
    if (e == std::string_view::npos) e = text.size();
    line = text.substr(pos, e - pos);
    pos = e + 1;
    ++lineno;
    if (line.size() > csv_max_line) fail(lineno, "longer than 16 MiB");
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return true;
  };
  std::string_view line;
  if (!next_line(line) || line.empty()) fail(0, "no header row");
  std::set<std::string_view> seen;
  for (const auto n : split(line)) {
    if (n.empty()) fail(1, "an empty column name");
    if (!seen.insert(n).second) fail(1, "column name '" + std::string(n) + "' appears twice");
    t.names.emplace_back(n);
  }
  t.columns.resize(t.names.size());
  while (next_line(line)) {
    if (line.empty()) continue;
    const auto f = split(line);
    if (f.size() != t.names.size())
      fail(lineno, "has " + std::to_string(f.size()) + " fields, the header has " + std::to_string(t.names.size()));
    for (std::size_t j = 0; j < f.size(); ++j) {
      double v = 0;
      const char* b = f[j].data();
      const char* e = b + f[j].size();
      while (b < e && *b == ' ') ++b;
      while (e > b && e[-1] == ' ') --e;
      const auto res = std::from_chars(b, e, v);
      if (b == e || res.ec != std::errc() || res.ptr != e) {
        std::string shown(f[j].substr(0, 40));
        for (char& c : shown)
          if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
        fail(lineno, "column '" + t.names[j] + "': '" + shown + (f[j].size() > 40 ? "..." : "") + "' is not a number");
      }
      t.columns[j].push_back(v);
    }
  }
  return t;
}

}  // namespace detail

/// Reads CSV text held in memory (name is used in messages).
inline csv_table read_csv_text(std::string_view text, const std::string& name = "<memory>") {
  return detail::parse_csv(text, name);
}

/// Reads a table written by write_csv (or any numeric CSV with a header).
inline csv_table read_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error("csv file '" + path + "': cannot open");
  std::ostringstream all;
  all << in.rdbuf();
  if (in.bad()) throw file_error("csv file '" + path + "': read failed");
  return detail::parse_csv(all.str(), path);
}

KEELER_NAMESPACE_END
