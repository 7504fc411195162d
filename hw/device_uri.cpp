// Shared by the URI readers; see the header.
#include "hw/device_uri.hpp"

#include <charconv>
#include <stdexcept>

namespace saccade::hw::internal {

void uri_error(std::string_view uri, const std::string& what) {
  throw std::invalid_argument("device URI '" + std::string(uri) + "': " + what);
}

long uri_long(std::string_view uri, std::string_view key, std::string_view v) {
  long out = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), out);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size()) {
    uri_error(uri, "'" + std::string(key) + "' is not an integer: '" + std::string(v) + "'");
  }
  return out;
}

std::chrono::milliseconds uri_timeout_ms(std::string_view uri, std::string_view key, std::string_view v) {
  const long ms = uri_long(uri, key, v);
  if (ms < 1 || ms > kMaxUriTimeoutMs) {
    uri_error(uri, "'" + std::string(key) + "' must be 1.." + std::to_string(kMaxUriTimeoutMs) + " ms, got " + std::string(v));
  }
  return std::chrono::milliseconds(ms);
}

std::map<std::string, std::string> split_uri_query(std::string_view uri, std::string_view& rest) {
  std::map<std::string, std::string> q;
  const auto qm = rest.find('?');
  if (qm == std::string_view::npos) return q;
  std::string_view query = rest.substr(qm + 1);
  rest = rest.substr(0, qm);
  while (!query.empty()) {
    const auto amp = query.find('&');
    const std::string_view kv = query.substr(0, amp);
    const auto eq = kv.find('=');
    if (eq == std::string_view::npos) uri_error(uri, "query item '" + std::string(kv) + "' has no '='");
    q[std::string(kv.substr(0, eq))] = std::string(kv.substr(eq + 1));
    query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
  }
  return q;
}

std::string take_uri_key(std::map<std::string, std::string>& query, const std::string& key) {
  const auto it = query.find(key);
  if (it == query.end()) return {};
  std::string v = std::move(it->second);
  query.erase(it);
  return v;
}

}  // namespace saccade::hw::internal
