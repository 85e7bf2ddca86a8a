#pragma once
/// The `key = value` text format of scenario and firmware configuration files: one entry per
/// line, `#` starts a comment, numbers comma-separated. Errors name the file, line and key.
/// Start-up code only (it allocates).
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace usv::cfg {

class KeyValueFile {
 public:
  /// Parses `text`; `name` is the file name used in messages. Unknown or repeated keys, and
  /// lines without '=', are errors.
  static std::optional<KeyValueFile> parse(const std::string& text, const std::string& name,
                                           const std::set<std::string>& known_keys, std::string& error);
  /// Reads and parses the file at `path`.
  static std::optional<KeyValueFile> load(const std::string& path, const std::set<std::string>& known_keys,
                                          std::string& error);

  bool has(const std::string& key) const { return entries_.contains(key); }
  /// The raw text of a key ("" when absent).
  std::string text(const std::string& key) const;

  /// `count` comma-separated finite numbers; false (and the error recorded) when the key is
  /// present but malformed, or absent and required. `positive` also requires every value > 0.
  bool numbers(const std::string& key, std::size_t count, bool required, bool positive, std::vector<double>& out);
  /// One number in [min, max] (inclusive).
  bool number_in(const std::string& key, bool required, double min, double max, double& out);
  /// An integer in [min, max].
  bool integer_in(const std::string& key, bool required, long min, long max, long& out);
  /// One word of `choices`.
  bool choice(const std::string& key, bool required, const std::set<std::string>& choices, std::string& out);

  /// Records an error about `key` (first error wins): "file:line: key 'k': what", or
  /// "file: missing key 'k'" when the key is absent.
  void fail(const std::string& key, const std::string& what);
  bool failed() const { return failed_; }
  const std::string& error() const { return error_; }
  const std::string& name() const { return name_; }

 private:
  struct Entry {
    std::string value;
    int line = 0;
  };
  std::string name_;
  std::map<std::string, Entry> entries_;
  bool failed_ = false;
  std::string error_;
};

/// Comma-separated finite numbers; false on any other text.
bool parse_numbers(const std::string& text, std::vector<double>& out);

}  // namespace usv::cfg
