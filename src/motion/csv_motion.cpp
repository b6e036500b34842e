// CSV motion tables (see csv_motion.hpp): '#' comment lines (the frame rate), header of names,
// then rows of numbers in their shortest exact form.
// Strict: every row has the header's field count, every field a finite number; '#' lines only
// before the header.
#include "motion/csv_motion.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <set>
#include <string_view>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "core/number_text.hpp"
#include "io/atomic_file.hpp"
#include "motion/text_io.hpp"

namespace rc::motion {

namespace {

bool valid_name(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ':')) return false;
  return true;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  size_t p = 0;
  while (true) {
    const size_t c = line.find(',', p);
    if (c == std::string_view::npos) {
      out.push_back(trim_blanks(line.substr(p)));
      return out;
    }
    out.push_back(trim_blanks(line.substr(p, c - p)));
    p = c + 1;
  }
}

}  // namespace

int CsvTable::find(const std::string& column) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == column) return static_cast<int>(i);
  return -1;
}

CsvTable parse_csv_motion(const std::string& text, const std::string& name, bool allow_nonfinite) {
  CsvTable t;
  std::string_view all(text);
  size_t pos = 0;
  int64_t line_no = 0;
  bool header = true;
  std::set<std::string> seen;
  while (pos < all.size()) {
    size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) end = all.size();
    const std::string_view line = all.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const std::string where = name + ":" + std::to_string(line_no);
    if (trim_blanks(line).empty()) rc::fail(where + ": empty line, expected " + (header ? "a header of column names" : "a row of numbers"));
    if (header && trim_blanks(line).front() == '#') {  // a comment line before the header
      read_frame_rate_line(trim_blanks(line), where, &t.fps);
      continue;
    }
    const std::vector<std::string_view> fields = split(line);
    if (header) {
      for (size_t i = 0; i < fields.size(); ++i) {
        if (!valid_name(fields[i]))
          rc::fail(where + ": header field " + std::to_string(i + 1) + " is " + core::quote_untrusted(fields[i]) +
                   ", expected a column name (letters, digits, _ - . :)");
        if (!seen.insert(std::string(fields[i])).second)
          rc::fail(where + ": header names column " + core::quote_untrusted(fields[i]) + " twice");
        t.columns.emplace_back(fields[i]);
      }
      header = false;
      continue;
    }
    if (fields.size() != t.columns.size())
      rc::fail(where + ": found " + std::to_string(fields.size()) + " fields, expected " + std::to_string(t.columns.size()) +
               " (the header's count)");
    for (size_t i = 0; i < fields.size(); ++i) {
      double v = 0.0;
      if (!parse_finite_double(fields[i], &v) && !(allow_nonfinite && parse_any_double(fields[i], &v)))
        rc::fail(where + ": column " + core::quote_untrusted(t.columns[i]) + " is " + core::quote_untrusted(fields[i]) +
                 ", expected a finite number");
      t.data.push_back(v);
    }
    ++t.rows;
  }
  if (header) rc::fail(name + ": " + (line_no == 0 ? "empty file" : "no header") + ", expected a header row of column names");
  return t;
}

CsvTable parse_csv_motion(const std::string& text, const std::string& name) { return parse_csv_motion(text, name, false); }

CsvTable read_csv_motion(const std::string& path) { return parse_csv_motion(read_text_file(path), core::shown_path(path), false); }

std::string format_csv_motion(const CsvTable& t) {
  if (t.columns.empty()) rc::fail("csv: a table needs at least one column");
  if (t.rows < 0 || static_cast<int64_t>(t.data.size()) != t.rows * static_cast<int64_t>(t.columns.size()))
    rc::fail("csv: " + std::to_string(t.data.size()) + " values for " + std::to_string(t.rows) + " rows x " +
             std::to_string(t.columns.size()) + " columns");
  std::set<std::string> seen;
  std::string out = t.fps > 0.0 && std::isfinite(t.fps) ? frame_rate_line(t.fps) : std::string();
  for (size_t i = 0; i < t.columns.size(); ++i) {
    if (!valid_name(t.columns[i])) rc::fail("csv: invalid column name " + core::quote_untrusted(t.columns[i]));
    if (!seen.insert(t.columns[i]).second) rc::fail("csv: duplicate column name " + core::quote_untrusted(t.columns[i]));
    if (i) out += ',';
    out += t.columns[i];
  }
  out += '\n';
  const size_t nc = t.columns.size();
  for (int64_t r = 0; r < t.rows; ++r) {
    for (size_t i = 0; i < nc; ++i) {
      const double v = t.data[static_cast<size_t>(r) * nc + i];
      if (!std::isfinite(v)) rc::fail("csv: non-finite value in row " + std::to_string(r) + ", column " + core::quote_untrusted(t.columns[i]));
      if (i) out += ',';
      out += core::shortest_text(v);
    }
    out += '\n';
  }
  return out;
}

void write_csv_motion(const std::string& path, const CsvTable& table) {
  std::string text;
  try {
    text = format_csv_motion(table);
  } catch (const rc::Error& e) {
    rc::fail(core::shown_path(path) + ": " + e.what());
  }
  io::write_file_atomic(path, text);
}

}  // namespace rc::motion
