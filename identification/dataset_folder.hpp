// The layout the identification datasets share (lens: identification/lens/lens_dataset.hpp;
// focus: identification/focus/focus_dataset.hpp): a folder with dataset.yaml holding the
// sensor's `pixel_pitch_m`, and index.csv, a header of known column names and one row per image.
#pragma once

#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace saccade::identification {

/// `pixel_pitch_m` of `directory`/dataset.yaml (the only key).
/// @throws std::runtime_error / model::config::ConfigError naming the file.
double read_dataset_pixel_pitch(const std::string& directory);

/// `directory`/index.csv opened and its header read.
struct DatasetIndex {
  std::string path;
  std::ifstream in;                       ///< positioned after the header
  std::vector<std::string> header;
  std::map<std::string, size_t> column;   ///< name -> field index
};
/// @throws std::runtime_error "<path>:1: ..." for a missing file, an unknown or repeated
///         column (listing `expected`), or a missing required column.
DatasetIndex open_dataset_index(const std::string& directory, const std::vector<std::string>& known,
                                const std::vector<std::string>& required, const std::string& expected);

/// One row of index.csv as the row reader hands it out: its fields by column name and the
/// prefix of its messages, "<index>: line N".
class DatasetRow {
 public:
  DatasetRow(const DatasetIndex& index, int line, std::vector<std::string> fields, std::string where)
      : index_(index), line_(line), fields_(std::move(fields)), where_(std::move(where)) {}
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] const std::string& where() const { return where_; }
  /// The field of column `name` ("" when the index has no such column).
  [[nodiscard]] const std::string& field(const std::string& name) const;
  /// The field of column `name` as a number. @throws std::runtime_error "<where>: column <name>: ..."
  [[nodiscard]] double number(const char* name) const;
  /// @throws std::runtime_error "<where>: column <name>: <message>"
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;

 private:
  const DatasetIndex& index_;
  int line_;
  std::vector<std::string> fields_;
  std::string where_;
};

/// Calls `read_row` for every non-blank row after the header, in order.
/// @throws std::runtime_error "<index>: line N: K fields, the header has M" for a row of the
///         wrong width, "<index>: no images listed" for an index without rows, or what
///         `read_row` throws.
void for_each_dataset_row(DatasetIndex& index, const std::function<void(const DatasetRow&)>& read_row);

}  // namespace saccade::identification
