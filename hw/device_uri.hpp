// The pieces every device-URI reader shares (hw/pan_tilt_uri.cpp, hw/visca/visca_uri.cpp): the
// error format "device URI '<uri>': <what>", integer values, and the `?key=value&...` query,
// split into a map the reader takes keys from, so whatever is left is an unknown key.
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <string_view>

namespace saccade::hw::internal {

/// @throws std::invalid_argument "device URI '<uri>': <what>".
[[noreturn]] void uri_error(std::string_view uri, const std::string& what);
/// The whole of `v` as an integer. @throws std::invalid_argument naming `key`.
long uri_long(std::string_view uri, std::string_view key, std::string_view v);
/// The longest reply timeout a device URI takes (`timeout_ms`): a minute. A reply later than
/// that is a dead link; the bound also keeps the value clear of overflow in the drivers'
/// microsecond and nanosecond clocks (a fuzzer found `timeout_ms=14750226666666666`).
inline constexpr long kMaxUriTimeoutMs = 60000;
/// The whole of `v` as a reply timeout in whole milliseconds, in [1, kMaxUriTimeoutMs].
/// @throws std::invalid_argument naming `key` and the bound.
std::chrono::milliseconds uri_timeout_ms(std::string_view uri, std::string_view key, std::string_view v);
/// Splits `rest` (the URI after its scheme) at '?' into the part before it (returned through
/// `rest`) and the query's key -> value map. @throws std::invalid_argument for an item without '='.
std::map<std::string, std::string> split_uri_query(std::string_view uri, std::string_view& rest);
/// Removes `key` from `query` and returns its value ("" if absent).
std::string take_uri_key(std::map<std::string, std::string>& query, const std::string& key);

}  // namespace saccade::hw::internal
