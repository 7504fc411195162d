// One reader for what both dataset formats share, so their messages stay the same.
#include "identification/dataset_folder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "identification/csv_line.hpp"
#include "model/config/yaml_config.hpp"
#include "model/io/input_file.hpp"

namespace saccade::identification {

namespace fs = std::filesystem;

double read_dataset_pixel_pitch(const std::string& directory) {
  const std::string yaml_path = (fs::path(directory) / "dataset.yaml").string();
  if (!fs::exists(yaml_path)) throw std::runtime_error(fmt::format("{}: missing (the dataset's sensor description)", yaml_path));
  const auto doc = model::config::ConfigDocument::load_file(yaml_path);
  const double pitch = doc.root().get_positive<double>("pixel_pitch_m");
  doc.check_all_used();
  return pitch;
}

DatasetIndex open_dataset_index(const std::string& directory, const std::vector<std::string>& known,
                                const std::vector<std::string>& required, const std::string& expected) {
  DatasetIndex ix;
  ix.path = (fs::path(directory) / "index.csv").string();
  if (fs::exists(ix.path)) model::io::check_input_file(ix.path, model::io::kMaxDataFileBytes);
  ix.in.open(ix.path);
  if (!ix.in) throw std::runtime_error(fmt::format("{}: cannot open the dataset index", ix.path));
  std::string line;
  if (!std::getline(ix.in, line)) throw std::runtime_error(fmt::format("{}: empty index (expected a header)", ix.path));
  ix.header = split_csv_line(line);
  for (size_t i = 0; i < ix.header.size(); ++i) {
    const std::string& name = ix.header[i];
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      throw std::runtime_error(fmt::format("{}: line 1: column {}: unknown column (expected {})", ix.path, name, expected));
    }
    if (!ix.column.emplace(name, i).second) throw std::runtime_error(fmt::format("{}: line 1: column {}: appears twice", ix.path, name));
  }
  for (const auto& r : required) {
    if (!ix.column.count(r)) throw std::runtime_error(fmt::format("{}: line 1: column {}: is missing", ix.path, r));
  }
  return ix;
}

const std::string& DatasetRow::field(const std::string& name) const {
  static const std::string kAbsent;
  const auto it = index_.column.find(name);
  return it == index_.column.end() ? kAbsent : fields_[it->second];
}

double DatasetRow::number(const char* name) const { return parse_csv_number(field(name), where_, name); }

void DatasetRow::fail(const std::string& name, const std::string& message) const {
  throw std::runtime_error(fmt::format("{}: column {}: {}", where_, name, message));
}

void for_each_dataset_row(DatasetIndex& index, const std::function<void(const DatasetRow&)>& read_row) {
  std::string line;
  bool any = false;
  for (int number = 2; std::getline(index.in, line); ++number) {
    if (is_blank_csv_line(line)) continue;
    std::string where = fmt::format("{}: line {}", index.path, number);
    std::vector<std::string> fields = split_csv_line(line);
    if (fields.size() != index.header.size()) {
      throw std::runtime_error(fmt::format("{}: {} fields, the header has {}", where, fields.size(), index.header.size()));
    }
    read_row(DatasetRow(index, number, std::move(fields), std::move(where)));
    any = true;
  }
  if (!any) throw std::runtime_error(fmt::format("{}: no images listed", index.path));
}

}  // namespace saccade::identification
