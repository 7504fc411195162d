// Strict YAML configuration reading shared by every config loader in saccade.
//
// Every read names the file and the dotted key in its error, in the one shape every config and
// data error in saccade has, FILE: dotted.key: message ("configs/step/pan_step.yaml: servo.kp:
// must be a number, got 'fast'"; config_error_message builds it). Reads mark keys as used, and
// ConfigDocument::check_all_used() turns any key nobody read into an error, so a misspelt key
// is reported instead of silently ignored. Loading refuses what a lenient reader would quietly
// accept: a file that is not a regular file or is larger than kMaxConfigBytes, a key given twice
// in one mapping (both lines named), a second YAML document, and a number that is NaN or
// infinite (every number a config holds is finite, except a limit read by get_limit_or). Bounded reads (get_in, check_in) name the
// key and both bounds (docs/input-limits.md lists the bounds).
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "model/field_error.hpp"

namespace saccade::model::config {

/// The one shape of a config or data error: "FILE: dotted.key: message", or "FILE: message"
/// when `key` is empty (the whole file is wrong). Every loader, and every plant, controller and
/// block whose parameters come from a config, reports through this (docs/design-notes.md).
[[nodiscard]] std::string config_error_message(std::string_view file, std::string_view key, std::string_view message);

/// Error in a configuration file; the message names the file and key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  /// "FILE: dotted.key: message" (config_error_message).
  ConfigError(std::string_view file, std::string_view key, std::string_view message)
      : std::runtime_error(config_error_message(file, key, message)) {}
};

class ConfigDocument;

/// The largest config file read [bytes]: configs are hand-written text of a few kB; anything
/// this large is the wrong file (a log, an image, /dev/zero).
inline constexpr std::uintmax_t kMaxConfigBytes = 4u << 20;

/// Whether a bound of ConfigNode::check_in admits the bound itself.
enum class Bound { kInclusive, kExclusive };

namespace internal {
/// What every node of one document shares: the file name and the set of keys read so far.
struct DocumentShared {
  std::string file;
  std::set<std::string> used;
};
}  // namespace internal

/// A node of a configuration document, with its dotted path for messages.
class ConfigNode {
 public:
  /// Required scalar. @throws ConfigError if missing or of the wrong type.
  template <class T>
  [[nodiscard]] T get(std::string_view key) const {
    return convert<T>(required(key), key);
  }
  /// Optional scalar with a default. @throws ConfigError if present and of the wrong type.
  template <class T>
  [[nodiscard]] T get_or(std::string_view key, const T& fallback) const {
    const auto node = find(key);
    return node ? convert<T>(*node, key) : fallback;
  }
  /// Optional scalar. @throws ConfigError if present and of the wrong type.
  template <class T>
  [[nodiscard]] std::optional<T> get_optional(std::string_view key) const {
    const auto node = find(key);
    if (!node) return std::nullopt;
    return convert<T>(*node, key);
  }
  /// Required list of numbers (or other scalars).
  template <class T>
  [[nodiscard]] std::vector<T> get_list(std::string_view key) const {
    const YAML::Node node = required(key);
    if (!node.IsSequence()) fail(key, "must be a list");
    std::vector<T> out;
    for (size_t i = 0; i < node.size(); ++i) {
      out.push_back(convert<T>(node[i], std::string(key) + "[" + std::to_string(i) + "]"));
    }
    return out;
  }

  /// Required number in [min, max] (min excluded with Bound::kExclusive: "must be > 0").
  /// @throws ConfigError naming the key, the value and both bounds.
  template <class T>
  [[nodiscard]] T get_in(std::string_view key, T min, T max, Bound lower = Bound::kInclusive) const {
    return check_in(key, get<T>(key), min, max, lower);
  }
  /// Required number > 0 (finite, as every number).
  template <class T>
  [[nodiscard]] T get_positive(std::string_view key) const {
    return get_in<T>(key, T{0}, std::numeric_limits<T>::max(), Bound::kExclusive);
  }
  /// Optional limit with a default: a number > 0, or `.inf` for "no limit" (the one kind of
  /// value where an infinite number means something). NaN or <= 0 fails naming the key.
  [[nodiscard]] double get_limit_or(std::string_view key, double fallback) const;
  /// Optional number with a default; a present value must be in [min, max] as get_in.
  template <class T>
  [[nodiscard]] T get_or_in(std::string_view key, const T& fallback, T min, T max, Bound lower = Bound::kInclusive) const {
    return has(key) ? get_in<T>(key, min, max, lower) : fallback;
  }
  /// `value` (read from `key` or derived from it) if it lies in [min, max]; else fails naming
  /// the key: "must be in (0, 3600], got 1e+09".
  template <class T>
  T check_in(std::string_view key, T value, T min, T max, Bound lower = Bound::kInclusive) const {
    const bool above_min = lower == Bound::kExclusive ? value > min : value >= min;
    if (!above_min || !(value <= max)) fail(key, range_message(static_cast<double>(value), static_cast<double>(min), static_cast<double>(max), lower));
    return value;
  }
  /// "must be in [min, max], got value" with readable numbers (shared with the CLI's checks).
  [[nodiscard]] static std::string range_message(double value, double min, double max, Bound lower);

  [[nodiscard]] bool has(std::string_view key) const { return find(key).has_value(); }
  /// A key renamed by the one config convention (docs/configs.md): if `old_key` is given,
  /// @throws ConfigError "FILE: dotted.old_key: renamed to 'new_key' (docs/configs.md)".
  void refuse_renamed(std::string_view old_key, std::string_view new_key) const;
  /// Whether `key` is present and holds a list.
  [[nodiscard]] bool is_list(std::string_view key) const {
    const auto node = find(key);
    return node && node->IsSequence();
  }
  /// Required list of exactly `n` numbers. @throws ConfigError naming the key.
  [[nodiscard]] std::vector<double> get_numbers(std::string_view key, size_t n) const {
    auto v = get_list<double>(key);
    if (v.size() != n) fail(key, "must have " + std::to_string(n) + " elements (got " + std::to_string(v.size()) + ")");
    return v;
  }
  /// Required matrix of `rows` x `cols` numbers written as a list of rows
  /// (`K: [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]`), returned row-major.
  /// @throws ConfigError naming the key (and the element, e.g. "K[0][1]") if it is not.
  [[nodiscard]] std::vector<double> get_matrix(std::string_view key, size_t rows, size_t cols) const;
  /// Required mapping child. @throws ConfigError if missing or not a mapping.
  [[nodiscard]] ConfigNode child(std::string_view key) const;
  /// Optional mapping child.
  [[nodiscard]] std::optional<ConfigNode> optional_child(std::string_view key) const;
  /// Required sequence of mappings.
  [[nodiscard]] std::vector<ConfigNode> children(std::string_view key) const;
  /// Keys of a mapping node, in file order (marks none of them as used).
  [[nodiscard]] std::vector<std::string> keys() const;

  /// `path` as written in this file, resolved against the file's folder when relative (so a
  /// config may name its neighbours: `axis: {file: ../plants/rsf5a_axis.yaml}`).
  [[nodiscard]] std::string resolve_path(const std::string& path) const;

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& file() const;
  /// Throws ConfigError "<file>: <path.key>: <what>" (`key` empty: about this node as a whole).
  [[noreturn]] void fail(std::string_view key, std::string_view what) const;
  /// `make()`, with what it throws on refusing values read from this node reported as
  /// ConfigError "<file>: <path.key>: <what>": a plant's, controller's or block's constructor
  /// throwing std::invalid_argument("kp must be > 0"), or a file it opens failing. The user
  /// learns which file and key to fix. A FieldError names its field, reported as the key below
  /// this node. A ConfigError from a read inside `make` passes unchanged.
  /// `key` empty names this node itself.
  template <class Make>
  auto build(std::string_view key, Make&& make) const -> decltype(make()) {
    try {
      return make();
    } catch (const ConfigError&) {
      throw;
    } catch (const FieldError& e) {
      fail(key.empty() ? e.field() : std::string(key) + "." + e.field(), e.message());
    } catch (const std::invalid_argument& e) {
      fail(key, e.what());
    } catch (const std::runtime_error& e) {
      fail(key, e.what());
    }
  }
  template <class Make>
  auto build(Make&& make) const -> decltype(make()) {
    return build(std::string_view{}, std::forward<Make>(make));
  }

 private:
  friend class ConfigDocument;
  ConfigNode(std::shared_ptr<internal::DocumentShared> doc, YAML::Node node, std::string path)
      : doc_(std::move(doc)), node_(std::move(node)), path_(std::move(path)) {}
  [[nodiscard]] std::string full_key(std::string_view key) const;
  [[nodiscard]] std::optional<YAML::Node> find(std::string_view key) const;
  [[nodiscard]] YAML::Node required(std::string_view key) const;
  template <class T>
  T convert(const YAML::Node& node, std::string_view key) const;

  std::shared_ptr<internal::DocumentShared> doc_;
  YAML::Node node_;
  std::string path_;
};

/// A parsed configuration file that tracks which keys have been read.
class ConfigDocument {
 public:
  /// Parses `file`. @throws ConfigError naming the file (unreadable, not a regular file, larger
  /// than kMaxConfigBytes, malformed YAML, a duplicate key, more than one document).
  static ConfigDocument load_file(const std::string& file);
  /// Parses YAML text; `name` stands in for the file name in messages.
  static ConfigDocument load_string(const std::string& text, const std::string& name);

  [[nodiscard]] ConfigNode root() const { return ConfigNode(shared_, root_, ""); }
  [[nodiscard]] const std::string& file() const { return shared_->file; }
  /// @throws ConfigError listing every key that no reader consumed.
  void check_all_used() const;

 private:
  ConfigDocument(YAML::Node root, std::string file)
      : root_(std::move(root)), shared_(std::make_shared<internal::DocumentShared>()) {
    shared_->file = std::move(file);
  }
  YAML::Node root_;
  std::shared_ptr<internal::DocumentShared> shared_;
};

template <class T>
T ConfigNode::convert(const YAML::Node& node, std::string_view key) const {
  if (!node.IsScalar()) {
    if constexpr (std::is_same_v<T, std::string>) fail(key, "must be a string");
    fail(key, "must be a scalar value");
  }
  try {
    const T value = node.as<T>();
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) fail(key, "must be a finite number, got '" + node.Scalar() + "'");
    }
    return value;
  } catch (const YAML::Exception&) {
    const char* kind = std::is_same_v<T, bool> ? "true or false"
                       : std::is_integral_v<T> ? "an integer"
                       : std::is_floating_point_v<T> ? "a number"
                                                     : "of the expected type";
    fail(key, std::string("must be ") + kind + ", got '" + node.Scalar() + "'");
  }
}

}  // namespace saccade::model::config
