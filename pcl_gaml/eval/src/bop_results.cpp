#include "pcl_gaml/eval/bop_results.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "pcl_gaml/error.h"
#include "pcl_gaml/io/atomic_file.h"

namespace pcl_gaml::eval {

namespace {

constexpr const char* kHeader = "scene_id,im_id,obj_id,score,R,t,time";
constexpr const char* kColumns[] = {"scene_id", "im_id", "obj_id", "score", "R", "t", "time"};
constexpr int kNumColumns = 7;

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

/// Where a parse error is: "line L, column C (name)".
struct Cell {
  const std::string& source;
  int line;
  int column;  // 1-based
  [[noreturn]] void fail(const std::string& what) const {
    throw FormatError(source, "line " + std::to_string(line) + ", column " +
                                  std::to_string(column) + " (" + kColumns[column - 1] + ")",
                      what);
  }
};

std::vector<double> parseNumbers(const std::string& text, const Cell& cell) {
  std::vector<double> out;
  std::istringstream is(text);
  std::string token;
  while (is >> token) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || errno == ERANGE || !std::isfinite(v))
      cell.fail("'" + token + "' is not a finite number");
    out.push_back(v);
  }
  return out;
}

double parseOne(const std::string& text, const Cell& cell) {
  const auto values = parseNumbers(text, cell);
  if (values.size() != 1) cell.fail("expected one number, got '" + text + "'");
  return values[0];
}

int parseInt(const std::string& text, const Cell& cell) {
  const double v = parseOne(text, cell);
  if (v != std::floor(v) || v < 0 || v > 2147483647.0)
    cell.fail("expected a non-negative integer, got '" + text + "'");
  return static_cast<int>(v);
}

std::vector<std::string> splitComma(const std::string& line) {
  std::vector<std::string> out(1);
  for (const char c : line) {
    if (c == ',') out.emplace_back();
    else out.back() += c;
  }
  return out;
}

}  // namespace

std::string formatBopResults(const std::vector<BopResult>& results) {
  std::ostringstream os;
  os << kHeader << '\n';
  for (const auto& r : results) {
    os << r.scene_id << ',' << r.im_id << ',' << r.obj_id << ',' << num(r.score) << ',';
    for (int i = 0; i < 9; ++i) os << (i ? " " : "") << num(r.object_to_camera.R(i / 3, i % 3));
    os << ',';
    for (int i = 0; i < 3; ++i) os << (i ? " " : "") << num(1000.0 * r.object_to_camera.t(i));
    os << ',' << num(r.time) << '\n';
  }
  return os.str();
}

std::vector<BopResult> parseBopResults(const std::string& text, const std::string& source) {
  std::vector<BopResult> out;
  std::istringstream is(text);
  std::string line;
  int line_no = 0;
  bool header_seen = false;
  while (std::getline(is, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (!header_seen) {
      if (line != kHeader)
        throw FormatError(source, "line " + std::to_string(line_no) + " (header)",
                          "expected '" + std::string(kHeader) + "', got '" + line + "'");
      header_seen = true;
      continue;
    }
    const auto cells = splitComma(line);
    if (static_cast<int>(cells.size()) != kNumColumns)
      throw FormatError(source, "line " + std::to_string(line_no),
                        "expected " + std::to_string(kNumColumns) + " columns, got " +
                            std::to_string(cells.size()));
    auto cell = [&](int column) { return Cell{source, line_no, column}; };
    BopResult r;
    r.scene_id = parseInt(cells[0], cell(1));
    r.im_id = parseInt(cells[1], cell(2));
    r.obj_id = parseInt(cells[2], cell(3));
    r.score = parseOne(cells[3], cell(4));
    const auto R = parseNumbers(cells[4], cell(5));
    if (R.size() != 9) cell(5).fail("expected 9 numbers, got " + std::to_string(R.size()));
    const auto t = parseNumbers(cells[5], cell(6));
    if (t.size() != 3) cell(6).fail("expected 3 numbers, got " + std::to_string(t.size()));
    r.time = parseOne(cells[6], cell(7));
    for (int i = 0; i < 9; ++i) r.object_to_camera.R(i / 3, i % 3) = R[i];
    for (int i = 0; i < 3; ++i) r.object_to_camera.t(i) = t[i] / 1000.0;
    out.push_back(r);
  }
  if (!header_seen) throw FormatError(source, "line 1 (header)", "file is empty");
  return out;
}

void writeBopResults(const std::string& path, const std::vector<BopResult>& results) {
  io::writeFileAtomically(path, formatBopResults(results));
}

std::vector<BopResult> readBopResults(const std::string& path) {
  return parseBopResults(io::readFile(path), path);
}

}  // namespace pcl_gaml::eval
