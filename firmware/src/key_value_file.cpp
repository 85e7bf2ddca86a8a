#include "key_value_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace usv::cfg {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// The parts one after the other, in one string (no temporaries per part).
template <class... Parts>
std::string concat(const Parts&... parts) {
  std::string out;
  ((out += parts), ...);
  return out;
}

std::string join(const std::set<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

}  // namespace

bool parse_numbers(const std::string& text, std::vector<double>& out) {
  out.clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = trim(item);
    errno = 0;
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end == nullptr || *end != '\0' || errno == ERANGE || !std::isfinite(x)) return false;
    out.push_back(x);
  }
  return !out.empty() && (text.empty() || trim(text).back() != ',');
}

std::optional<KeyValueFile> KeyValueFile::parse(const std::string& text, const std::string& name,
                                                const std::set<std::string>& known_keys, std::string& error) {
  KeyValueFile file;
  file.name_ = name;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;
    const auto eq = line.find('=');
    const std::string where = concat(name, ":", std::to_string(line_no), ": ");
    if (eq == std::string::npos) {
      error = concat(where, "expected 'key = value', got '", line, "'");
      return std::nullopt;
    }
    const std::string key = trim(line.substr(0, eq));
    if (!known_keys.contains(key)) {
      error = concat(where, "unknown key '", key, "'");
      return std::nullopt;
    }
    const auto it = file.entries_.find(key);
    if (it != file.entries_.end()) {
      error = concat(where, "key '", key, "' given twice (first on line ", std::to_string(it->second.line), ")");
      return std::nullopt;
    }
    file.entries_[key] = Entry{trim(line.substr(eq + 1)), line_no};
  }
  return file;
}

std::optional<KeyValueFile> KeyValueFile::load(const std::string& path, const std::set<std::string>& known_keys,
                                               std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot read " + path;
    return std::nullopt;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path, known_keys, error);
}

std::string KeyValueFile::text(const std::string& key) const {
  const auto it = entries_.find(key);
  return it == entries_.end() ? std::string() : it->second.value;
}

void KeyValueFile::fail(const std::string& key, const std::string& what) {
  if (failed_) return;
  failed_ = true;
  const auto it = entries_.find(key);
  error_ = it == entries_.end() ? name_ + ": missing key '" + key + "'"
                                : name_ + ":" + std::to_string(it->second.line) + ": key '" + key + "': " + what;
}

bool KeyValueFile::numbers(const std::string& key, std::size_t count, bool required, bool positive,
                           std::vector<double>& out) {
  const auto it = entries_.find(key);
  if (it == entries_.end()) {
    if (required) fail(key, "");
    return false;
  }
  if (!parse_numbers(it->second.value, out) || out.size() != count) {
    fail(key, "expected " + std::to_string(count) + (count == 1 ? " number" : " comma-separated numbers") +
                  ", got '" + it->second.value + "'");
    return false;
  }
  if (positive && !std::all_of(out.begin(), out.end(), [](double x) { return x > 0.0; })) {
    fail(key, "expected positive values, got '" + it->second.value + "'");
    return false;
  }
  return true;
}

bool KeyValueFile::number_in(const std::string& key, bool required, double min, double max, double& out) {
  std::vector<double> v;
  if (!numbers(key, 1, required, false, v)) return false;
  if (v[0] < min || v[0] > max) {
    std::ostringstream what;
    what << "expected a number in [" << min << ", " << max << "], got '" << text(key) << "'";
    fail(key, what.str());
    return false;
  }
  out = v[0];
  return true;
}

bool KeyValueFile::integer_in(const std::string& key, bool required, long min, long max, long& out) {
  std::vector<double> v;
  if (!numbers(key, 1, required, false, v)) return false;
  if (v[0] != std::floor(v[0]) || v[0] < static_cast<double>(min) || v[0] > static_cast<double>(max)) {
    fail(key, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got '" +
                  text(key) + "'");
    return false;
  }
  out = static_cast<long>(v[0]);
  return true;
}

bool KeyValueFile::choice(const std::string& key, bool required, const std::set<std::string>& choices,
                          std::string& out) {
  if (!has(key)) {
    if (required) fail(key, "");
    return false;
  }
  const std::string value = text(key);
  if (!choices.contains(value)) {
    fail(key, "expected one of " + join(choices) + ", got '" + value + "'");
    return false;
  }
  out = value;
  return true;
}

}  // namespace usv::cfg
