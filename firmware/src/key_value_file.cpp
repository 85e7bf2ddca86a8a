#include "key_value_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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
    double x = 0.0;
    if (!parse_number(trim(item), x)) return false;
    out.push_back(x);
  }
  return !out.empty() && (text.empty() || trim(text).back() != ',');
}

std::string quoted(std::string_view text) { return "'" + printable(text) + "'"; }

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

std::string exact_text(double x) {
  char buf[64];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    double back = 0.0;
    if (parse_number(buf, back) && back == x) break;
  }
  return buf;
}

std::string range_text(const bounds::Range& range) {
  return concat(range.min_open ? "(" : "[", number_text(range.min), ", ", number_text(range.max), range.max_open ? ")" : "]");
}

std::string range_text(const bounds::IntRange& range) {
  return concat("[", std::to_string(range.min), ", ", std::to_string(range.max), "]");
}

bool read_text_file(const std::string& path, std::string& text, std::string& error, std::string_view what) {
  const std::string named = concat(std::string(what), printable(path, 0));
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot read " + named;
    return false;
  }
  // Read at most one byte more than allowed: a device or a huge file is never read whole.
  text.assign(kMaxFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) {
    error = "cannot read " + named;
    return false;
  }
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxFileBytes) {
    error = concat(named, " is larger than ", std::to_string(kMaxFileBytes), " bytes");
    return false;
  }
  return true;
}

std::optional<KeyValueFile> KeyValueFile::parse(const std::string& text, const std::string& name,
                                                const std::set<std::string>& known_keys, std::string& error) {
  KeyValueFile file;
  file.name_ = printable(name, 0);
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;
    const auto eq = line.find('=');
    const std::string where = concat(file.name_, ":", std::to_string(line_no), ": ");
    if (eq == std::string::npos) {
      error = concat(where, "expected 'key = value', got ", quoted(line));
      return std::nullopt;
    }
    const std::string key = trim(line.substr(0, eq));
    if (!known_keys.contains(key)) {
      error = concat(where, "unknown key ", quoted(key));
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
  std::string text;
  if (!read_text_file(path, text, error)) return std::nullopt;
  return parse(text, path, known_keys, error);
}

std::string KeyValueFile::text(const std::string& key) const {
  const auto it = entries_.find(key);
  return it == entries_.end() ? std::string() : it->second.value;
}

void KeyValueFile::fail(const std::string& key, const std::string& what) {
  if (failed_) return;
  failed_ = true;
  const auto it = entries_.find(key);
  error_ = it == entries_.end() ? concat(name_, ": missing key '", printable(key), "'")
                                : concat(name_, ":", std::to_string(it->second.line), ": key '", printable(key),
                                         "': ", what);
}

bool KeyValueFile::numbers(const std::string& key, std::size_t count, bool required, const bounds::Range& each,
                           std::vector<double>& out) {
  const auto it = entries_.find(key);
  if (it == entries_.end()) {
    if (required) fail(key, "");
    return false;
  }
  const std::string count_text = count == 1 ? "1 number" : std::to_string(count) + " comma-separated numbers";
  if (!parse_numbers(it->second.value, out) || out.size() != count) {
    fail(key, concat("expected ", count_text, ", got ", quoted(it->second.value)));
    return false;
  }
  if (!std::all_of(out.begin(), out.end(), [&each](double x) { return bounds::check(x, each) == bounds::Check::kOk; })) {
    fail(key, concat("expected ", count == 1 ? "a number" : count_text + " each", " in ", range_text(each), ", got ",
                     quoted(it->second.value)));
    return false;
  }
  return true;
}

bool KeyValueFile::number_in(const std::string& key, bool required, const bounds::Range& range, double& out) {
  std::vector<double> v;
  if (!numbers(key, 1, required, range, v)) return false;
  out = v[0];
  return true;
}

bool KeyValueFile::integer_in(const std::string& key, bool required, const bounds::IntRange& range, long& out) {
  std::vector<double> v;
  const bounds::Range as_real{static_cast<double>(range.min), static_cast<double>(range.max)};
  const auto it = entries_.find(key);
  if (it == entries_.end()) {
    if (required) fail(key, "");
    return false;
  }
  if (!parse_numbers(it->second.value, v) || v.size() != 1 || v[0] != std::floor(v[0]) ||
      bounds::check(v[0], as_real) != bounds::Check::kOk) {
    fail(key, concat("expected an integer in ", range_text(range), ", got ", quoted(it->second.value)));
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
    fail(key, concat("expected one of ", join(choices), ", got ", quoted(value)));
    return false;
  }
  out = value;
  return true;
}

}  // namespace usv::cfg
