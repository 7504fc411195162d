// Strict YAML reading; see yaml_config.hpp.
#include "model/config/yaml_config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <unordered_map>

#include "model/io/input_file.hpp"

namespace saccade::model::config {

const std::string& ConfigNode::file() const { return doc_->file; }

std::string ConfigNode::resolve_path(const std::string& path) const {
  const std::filesystem::path p(path);
  return p.is_absolute() ? path : (std::filesystem::path(file()).parent_path() / p).string();
}

std::string ConfigNode::full_key(std::string_view key) const {
  if (key.empty()) return path_;
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string config_error_message(std::string_view file, std::string_view key, std::string_view message) {
  if (key.empty()) return fmt::format("{}: {}", file, message);
  return fmt::format("{}: {}: {}", file, key, message);
}

void ConfigNode::fail(std::string_view key, std::string_view what) const { throw ConfigError(file(), full_key(key), what); }

void ConfigNode::refuse_renamed(std::string_view old_key, std::string_view new_key) const {
  if (has(old_key)) fail(old_key, "renamed to '" + std::string(new_key) + "' (docs/configs.md)");
}

std::optional<YAML::Node> ConfigNode::find(std::string_view key) const {
  if (!node_.IsMap()) return std::nullopt;
  const YAML::Node child = node_[std::string(key)];
  if (!child.IsDefined() || child.IsNull()) return std::nullopt;
  doc_->used.insert(full_key(key));
  return child;
}

namespace {
// Levenshtein distance, to recognise a misspelt key next to a missing one.
size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}
}  // namespace

YAML::Node ConfigNode::required(std::string_view key) const {
  auto node = find(key);
  if (node) return *node;
  if (node_.IsMap()) {
    for (const auto& kv : node_) {
      const std::string sibling = kv.first.as<std::string>();
      if (key.size() >= 4 && sibling != key && !doc_->used.count(full_key(sibling)) && edit_distance(sibling, key) <= std::max<size_t>(1, key.size() / 4)) {
        fail(key, fmt::format("is missing; unknown key '{}' looks like a misspelling of it", full_key(sibling)));
      }
    }
  }
  fail(key, "is missing");
}

ConfigNode ConfigNode::child(std::string_view key) const {
  const YAML::Node node = required(key);
  if (!node.IsMap()) fail(key, "must be a mapping");
  return ConfigNode(doc_, node, full_key(key));
}

std::vector<double> ConfigNode::get_matrix(std::string_view key, size_t rows, size_t cols) const {
  const YAML::Node node = required(key);
  const std::string shape = fmt::format("must be a {}x{} matrix written as a list of {} rows", rows, cols, rows);
  if (!node.IsSequence() || node.size() != rows) fail(key, shape);
  std::vector<double> out;
  for (size_t i = 0; i < rows; ++i) {
    const std::string row_key = fmt::format("{}[{}]", key, i);
    if (!node[i].IsSequence() || node[i].size() != cols) fail(row_key, fmt::format("must be a list of {} numbers", cols));
    for (size_t j = 0; j < cols; ++j) out.push_back(convert<double>(node[i][j], fmt::format("{}[{}]", row_key, j)));
  }
  return out;
}

std::optional<ConfigNode> ConfigNode::optional_child(std::string_view key) const {
  const auto node = find(key);
  if (!node) return std::nullopt;
  if (!node->IsMap()) fail(key, "must be a mapping");
  return ConfigNode(doc_, *node, full_key(key));
}

std::vector<ConfigNode> ConfigNode::children(std::string_view key) const {
  const YAML::Node node = required(key);
  if (!node.IsSequence()) fail(key, "must be a list");
  std::vector<ConfigNode> out;
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string path = full_key(key) + "[" + std::to_string(i) + "]";
    if (!node[i].IsMap()) throw ConfigError(file(), path, "must be a mapping");
    doc_->used.insert(path);
    out.push_back(ConfigNode(doc_, node[i], path));
  }
  return out;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

std::string ConfigNode::range_message(double value, double min, double max, Bound lower) {
  if (max >= std::numeric_limits<double>::max()) {
    return fmt::format("must be {} {:g}, got {:g}", lower == Bound::kExclusive ? ">" : ">=", min, value);
  }
  return fmt::format("must be in {}{:g}, {:g}], got {:g}", lower == Bound::kExclusive ? "(" : "[", min, max, value);
}

double ConfigNode::get_limit_or(std::string_view key, double fallback) const {
  const auto node = find(key);
  if (!node) return fallback;
  double value = 0.0;
  if (!node->IsScalar() || !YAML::convert<double>::decode(*node, value) || !(value > 0.0)) {
    fail(key, fmt::format("must be a number > 0 or .inf (no limit), got '{}'", node->IsScalar() ? node->Scalar() : "a list or mapping"));
  }
  return value;
}

ConfigDocument ConfigDocument::load_file(const std::string& file) {
  std::string text;
  try {
    text = io::read_input_file(file, kMaxConfigBytes);
  } catch (const std::runtime_error& e) {
    throw ConfigError(e.what());
  }
  return load_string(text, file);
}

namespace {
// Every mapping holds each key once: yaml-cpp keeps duplicates and node[key] returns the first,
// so a second `max_velocity_rad_s:` written below the first would silently do nothing. Also
// refuses keys that are not plain scalars (`? [a, b]: c`), which no config reader can name.
// Aliases may share nodes, so the walk counts what it visits and stops at a bound rather than
// expanding a "billion laughs" document.
void check_mappings(const YAML::Node& node, const std::string& path, const std::string& name, std::size_t& visited) {
  constexpr std::size_t kMaxNodes = 1'000'000;
  if (++visited > kMaxNodes) {
    throw ConfigError(fmt::format("{}: more than {} YAML nodes (aliases expanding?); a config is a few hundred", name, kMaxNodes));
  }
  if (node.IsMap()) {
    std::unordered_map<std::string, int> lines;  // key -> 1-based line of its first occurrence
    for (const auto& kv : node) {
      const int line = kv.first.Mark().line + 1;
      if (!kv.first.IsScalar()) {
        throw ConfigError(name, path, fmt::format("line {}: a key must be a plain name", line));
      }
      const std::string& key = kv.first.Scalar();
      const std::string full = path.empty() ? key : path + "." + key;
      const auto [it, inserted] = lines.emplace(key, line);
      if (!inserted) {
        throw ConfigError(name, full, fmt::format("is given twice (lines {} and {}); remove one", it->second, line));
      }
      check_mappings(kv.second, full, name, visited);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) check_mappings(node[i], path + "[" + std::to_string(i) + "]", name, visited);
  }
}
// Parse events are ignored: only where documents start matters.
class DocumentStarts final : public YAML::EventHandler {
 public:
  int last_start_line = 0;
  void OnDocumentStart(const YAML::Mark& mark) override { last_start_line = mark.line + 1; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// The line where a second document starts, if there is one. Asks the parser for at most two
// documents: YAML::LoadAll, which asks until there are none, never returns on some malformed
// inputs with yaml-cpp 0.7 (found by fuzzing, docs/fuzzing.md).
std::optional<int> second_document_line(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  if (!parser.HandleNextDocument(starts)) return std::nullopt;
  if (!parser.HandleNextDocument(starts)) return std::nullopt;
  return starts.last_start_line;
}

}  // namespace

ConfigDocument ConfigDocument::load_string(const std::string& text, const std::string& name) {
  try {
    YAML::Node root = YAML::Load(text);
    if (const auto second = second_document_line(text)) {
      throw ConfigError(fmt::format("{}: holds more than one YAML document (a second one starts at line {}); a config is one document",
                                    name, *second));
    }
    if (!root.IsMap()) throw ConfigError(fmt::format("{}: the top level must be a mapping", name));
    std::size_t visited = 0;
    check_mappings(root, "", name, visited);
    return ConfigDocument(std::move(root), name);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}: malformed YAML at line {}, column {}: {}", name, e.mark.line + 1,
                                  e.mark.column + 1, e.msg));
  }
}

namespace {
void collect_unused(const YAML::Node& node, const std::string& path, const std::set<std::string>& used,
                    std::vector<std::string>& unused) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = path.empty() ? kv.first.as<std::string>() : path + "." + kv.first.as<std::string>();
      if (!used.count(key)) {
        unused.push_back(key);
        continue;
      }
      collect_unused(kv.second, key, used, unused);
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      const std::string key = path + "[" + std::to_string(i) + "]";
      if (used.count(key)) collect_unused(node[i], key, used, unused);
    }
  }
}
}  // namespace

void ConfigDocument::check_all_used() const {
  std::vector<std::string> unused;
  collect_unused(root_, "", shared_->used, unused);
  if (unused.empty()) return;
  // The first unknown key is the location; the others follow, so one run names them all.
  std::string also;
  for (size_t i = 1; i < unused.size(); ++i) also += (also.empty() ? " (also unknown: " : ", ") + unused[i];
  if (!also.empty()) also += ")";
  throw ConfigError(shared_->file, unused.front(), "unknown key" + also);
}

}  // namespace saccade::model::config
