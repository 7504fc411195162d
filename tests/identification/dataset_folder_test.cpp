// The index.csv reader both identification datasets use (identification/dataset_folder.hpp):
// rows by column name with messages "<index>: line N: column C: ...", blank lines skipped, a
// row of the wrong width and an index without rows refused.
#include "identification/dataset_folder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/scratch_dir.hpp"

namespace saccade::identification {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

std::filesystem::path index_with(const std::string& name, const std::string& text) {
  const auto dir = test_support::scratch_root() / name;
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "index.csv") << text;
  return dir;
}

TEST(DatasetIndexRows, RowsByColumnNameBlankLinesSkipped) {
  const auto dir = index_with("dataset_rows", "image,depth_m\na.png,0.5\n\n  \nb.png,1.25\n");
  DatasetIndex ix = open_dataset_index(dir.string(), {"image", "depth_m", "size_m"}, {"image"}, "image, depth_m");
  std::vector<std::pair<int, double>> seen;
  for_each_dataset_row(ix, [&](const DatasetRow& r) {
    EXPECT_EQ(r.field("size_m"), "");  // a known column the index does not have
    seen.emplace_back(r.line(), r.number("depth_m"));
  });
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0], (std::pair{2, 0.5}));
  EXPECT_EQ(seen[1], (std::pair{5, 1.25}));  // lines 3 and 4 are blank
}

TEST(DatasetIndexRows, MessagesNameTheLineAndTheColumn) {
  const auto dir = index_with("dataset_rows_bad", "image,depth_m\na.png,0.5\nb.png\n");
  DatasetIndex ix = open_dataset_index(dir.string(), {"image", "depth_m"}, {"image"}, "image, depth_m");
  const std::string path = (dir / "index.csv").string();
  EXPECT_EQ(error_of([&] { for_each_dataset_row(ix, [](const DatasetRow& r) { r.fail("depth_m", "must be > 1"); }); }),
            path + ": line 2: column depth_m: must be > 1");
  DatasetIndex again = open_dataset_index(dir.string(), {"image", "depth_m"}, {"image"}, "image, depth_m");
  EXPECT_EQ(error_of([&] { for_each_dataset_row(again, [](const DatasetRow&) {}); }),
            path + ": line 3: 1 fields, the header has 2");
}

TEST(DatasetIndexRows, AnIndexWithoutRowsIsRefused) {
  const auto dir = index_with("dataset_rows_none", "image\n\n");
  DatasetIndex ix = open_dataset_index(dir.string(), {"image"}, {"image"}, "image");
  EXPECT_EQ(error_of([&] { for_each_dataset_row(ix, [](const DatasetRow&) {}); }),
            (dir / "index.csv").string() + ": no images listed");
}

}  // namespace
}  // namespace saccade::identification
