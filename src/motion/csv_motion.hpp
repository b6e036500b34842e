// A plain CSV table format for motion: optional '#' comment lines, among them the frame rate
// ("# frame rate: 25 Hz", which the writer puts first when it knows the rate), a header row of
// column names, then one frame per row of comma-separated numbers written as the shortest text that reads back exactly (lossless round trip). Errors (ragged rows, bad or
// duplicate header names, non-numeric, NaN/Inf) name file and line. Column naming for clips is
// defined in clip.hpp / docs/motion_formats.md. Does not quote fields (names cannot contain
// commas, quotes or spaces).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rc::motion {

struct CsvTable {
  std::vector<std::string> columns;
  int64_t rows = 0;
  std::vector<double> data;  // rows x columns.size(), row-major
  double fps = 0.0;          // the rate the "# frame rate: R Hz" line states (written when > 0); 0: none

  int find(const std::string& column) const;  // -1 if absent
};

CsvTable read_csv_motion(const std::string& path);
CsvTable parse_csv_motion(const std::string& text, const std::string& name);
// With allow_nonfinite, NaN/Inf fields are kept (for `reschunk inspect`).
CsvTable parse_csv_motion(const std::string& text, const std::string& name, bool allow_nonfinite);
void write_csv_motion(const std::string& path, const CsvTable& table);  // temp file + rename
std::string format_csv_motion(const CsvTable& table);

}  // namespace rc::motion
