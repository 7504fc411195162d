// Named-column identification logs; see column_log.hpp.
#include "identification/column_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "identification/csv_line.hpp"
#include "model/io/input_file.hpp"

namespace saccade::identification {

namespace {

bool is_comment_or_blank(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r");
  return first == std::string::npos || line[first] == '#';
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::size_t ColumnLog::index_of(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::logic_error(fmt::format("column log: the format has no column '{}'", name));
  return static_cast<std::size_t>(it - names.begin());
}

bool ColumnLog::has(const std::string& name) const { return present[index_of(name)]; }

const std::vector<double>& ColumnLog::column(const std::string& name) const { return columns[index_of(name)]; }

ColumnLog read_column_log(const std::filesystem::path& file, const ColumnLogFormat& format) {
  const std::string name = file.string();
  model::io::check_input_file(file, model::io::kMaxDataFileBytes);
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot be opened for reading", name));
  auto fail = [&](std::size_t line, const std::string& what) {
    throw std::runtime_error(fmt::format("{}: line {}: {}", name, line, what));
  };

  std::string line;
  std::size_t line_no = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    if (is_comment_or_blank(line)) continue;
    header = split_csv_line(line);
    break;
  }
  if (header.empty()) throw std::runtime_error(fmt::format("{}: no header line (file is empty)", name));

  const std::size_t header_line = line_no;
  ColumnLog log;
  log.source = name;
  log.names = format.known;
  log.columns.assign(format.known.size(), {});
  log.present.assign(format.known.size(), false);
  // field index -> column index in `format.known`
  std::vector<std::size_t> slot(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) {
    const auto known = std::find(format.known.begin(), format.known.end(), header[c]);
    if (known == format.known.end()) {
      fail(header_line, fmt::format("column {}: unknown column (known: {})", header[c], join(format.known)));
    }
    if (std::find(header.begin(), header.begin() + static_cast<std::ptrdiff_t>(c), header[c]) !=
        header.begin() + static_cast<std::ptrdiff_t>(c)) {
      fail(header_line, fmt::format("column {}: appears twice", header[c]));
    }
    slot[c] = static_cast<std::size_t>(known - format.known.begin());
    log.present[slot[c]] = true;
  }
  for (const auto& col : format.required) {
    if (std::find(header.begin(), header.end(), col) == header.end()) {
      fail(header_line, fmt::format("column {}: is missing (header has: {})", col, join(header)));
    }
  }
  if (format.header_problem) {
    const std::string problem = format.header_problem(header);
    if (!problem.empty()) fail(header_line, problem);
  }
  const auto t_field = static_cast<std::size_t>(std::find(header.begin(), header.end(), format.known.front()) - header.begin());
  std::vector<double>& t = log.columns.front();

  while (std::getline(in, line)) {
    ++line_no;
    if (is_comment_or_blank(line)) continue;
    const auto fields = split_csv_line(line);
    if (fields.size() != header.size()) fail(line_no, fmt::format("has {} fields, the header has {}", fields.size(), header.size()));
    const std::string where = fmt::format("{}: line {}", name, line_no);
    if (t_field < fields.size()) {
      const double now = parse_csv_number(fields[t_field], where, header[t_field].c_str());
      if (!t.empty() && !(now > t.back())) {
        fail(line_no, fmt::format("column {}: {} does not increase (previous row: {})", header[t_field], now, t.back()));
      }
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      log.columns[slot[c]].push_back(parse_csv_number(fields[c], where, header[c].c_str()));
    }
  }
  if (in.bad()) throw std::runtime_error(fmt::format("{}: read error after line {}", name, line_no));
  if (t.size() < format.min_rows) {
    throw std::runtime_error(fmt::format("{}: has {} data rows, at least {} are needed", name, t.size(), format.min_rows));
  }
  return log;
}

void check_log_columns(const std::string& source, const std::vector<double>& t, const std::vector<NamedColumn>& columns,
                       std::size_t min_rows) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(fmt::format("{}: {}", source, what)); };
  const std::size_t n = t.size();
  if (n < min_rows) fail(fmt::format("has {} samples, at least {} are needed", n, min_rows));
  for (const auto& c : columns) {
    if (c.logged() && c.samples->size() != n) fail(fmt::format("column '{}' has {} samples, 't' has {}", c.name, c.samples->size(), n));
  }
  for (std::size_t k = 0; k < n; ++k) {
    bool finite = std::isfinite(t[k]);
    for (const auto& c : columns) finite = finite && (!c.logged() || std::isfinite((*c.samples)[k]));
    if (!finite) fail(fmt::format("sample {} is not finite", k));
    if (k > 0 && !(t[k] > t[k - 1])) fail(fmt::format("t must increase strictly (sample {}: {} after {})", k, t[k], t[k - 1]));
  }
}

std::string column_log_csv(const std::vector<double>& t, const std::vector<NamedColumn>& columns) {
  std::string out = "t";
  for (const auto& c : columns) {
    if (c.logged()) out += fmt::format(",{}", c.name);
  }
  out += "\n";
  for (std::size_t k = 0; k < t.size(); ++k) {
    out += fmt::format("{:.17g}", t[k]);
    for (const auto& c : columns) {
      if (c.logged()) out += fmt::format(",{:.17g}", (*c.samples)[k]);
    }
    out += "\n";
  }
  return out;
}

}  // namespace saccade::identification
