#pragma once
/// The `key = value` text format of scenario and firmware configuration files: one entry per
/// line, `#` starts a comment, numbers comma-separated. Errors name the file, line and key.
/// Also the number parsing and message wording every input of both programs shares (files and
/// command lines): numbers by std::from_chars, never an exception, values checked against
/// common/input_bounds.hpp, text shown escaped. Start-up code only (it allocates).
#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "common/input_bounds.hpp"
#include "hal/text.hpp"

namespace usv::cfg {

/// Files larger than this are refused unread (a scenario or configuration is a few hundred bytes).
inline constexpr std::size_t kMaxFileBytes = 1 << 20;
/// Messages show at most this many bytes of a value, then "...".
inline constexpr std::size_t kMaxShownBytes = 64;

class KeyValueFile {
 public:
  /// Parses `text`; `name` is the file name used in messages. Unknown or repeated keys, and
  /// lines without '=', are errors.
  static std::optional<KeyValueFile> parse(const std::string& text, const std::string& name,
                                           const std::set<std::string>& known_keys, std::string& error);
  /// Reads (read_text_file) and parses the file at `path`.
  static std::optional<KeyValueFile> load(const std::string& path, const std::set<std::string>& known_keys,
                                          std::string& error);

  bool has(const std::string& key) const { return entries_.contains(key); }
  /// The raw text of a key ("" when absent).
  std::string text(const std::string& key) const;

  /// `count` comma-separated finite numbers, each inside `each`; false (and the error recorded)
  /// when the key is present but malformed or out of range, or absent and required.
  bool numbers(const std::string& key, std::size_t count, bool required, const bounds::Range& each,
               std::vector<double>& out);
  /// One number inside `range`.
  bool number_in(const std::string& key, bool required, const bounds::Range& range, double& out);
  /// An integer inside `range` ("3" or "3.0").
  bool integer_in(const std::string& key, bool required, const bounds::IntRange& range, long& out);
  /// One word of `choices`.
  bool choice(const std::string& key, bool required, const std::set<std::string>& choices, std::string& out);

  /// Records an error about `key` (first error wins): "file:line: key 'k': what", or
  /// "file: missing key 'k'" when the key is absent. `what` must already be printable.
  void fail(const std::string& key, const std::string& what);
  bool failed() const { return failed_; }
  /// What a reader returns at its end: `value`, or nullopt with the first error in `error`.
  template <class T>
  std::optional<T> finish(T value, std::string& error) const {
    if (failed_) {
      error = error_;
      return std::nullopt;
    }
    return value;
  }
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

/// One finite number, one whole number: hal/text.hpp (the link spec reads numbers the same way).
using hal::parse_integer;
using hal::parse_number;
/// Comma-separated finite numbers (blanks around each allowed); false on any other text.
bool parse_numbers(const std::string& text, std::vector<double>& out);

/// `text` fit for one line of a terminal (hal::printable), cut after kMaxShownBytes by default.
inline std::string printable(std::string_view text, std::size_t max_bytes = kMaxShownBytes) {
  return hal::printable(text, max_bytes);
}
/// printable(text) in single quotes.
std::string quoted(std::string_view text);
/// x as the messages write it (10 significant digits).
std::string number_text(double x);
/// The shortest text that reads back as exactly x (what a written configuration holds).
std::string exact_text(double x);
/// "[0.01, 1]", "(0, 86400]": the interval as the messages write it.
std::string range_text(const bounds::Range& range);
std::string range_text(const bounds::IntRange& range);

/// The whole file at `path`, or false with a one-line error ("cannot read WHAT PATH", "WHAT PATH is
/// larger than 1048576 bytes"; `what` is e.g. "scenario file ").
bool read_text_file(const std::string& path, std::string& text, std::string& error, std::string_view what = "");

}  // namespace usv::cfg
