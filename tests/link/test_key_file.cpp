// load_key_file (hal/link/linux): the formats, the permission and file-kind refusals, one-line
// errors that name the file and never show the key, the key untouched on a refusal.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "link/fleet_key.hpp"
#include "link/key_file.hpp"

namespace usv::link {
namespace key_file_tests {

// The key of the tests and its hex form.
std::array<std::uint8_t, kKeyBytes> key_bytes() {
  std::array<std::uint8_t, kKeyBytes> b{};
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::uint8_t>(0xF0u - 7u * i);
  return b;
}
std::string key_hex(bool upper = false) {
  std::string s;
  for (std::uint8_t b : key_bytes()) {
    char buf[3];
    std::snprintf(buf, sizeof buf, upper ? "%02X" : "%02x", b);
    s += buf;
  }
  return s;
}

class KeyFile : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(init_crypto(), CryptoStatus::kOk);
    char tmpl[] = "/tmp/usv_key_test_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    for (const std::string& f : files_) {
      ::chmod(f.c_str(), 0600);
      std::remove(f.c_str());
    }
    ::rmdir(dir_.c_str());
  }
  // Writes `content` to dir/name with `mode`.
  std::string write(const std::string& name, const std::string& content, mode_t mode) {
    const std::string path = dir_ + "/" + name;
    {
      std::ofstream out(path, std::ios::binary);
      out << content;
    }
    EXPECT_EQ(::chmod(path.c_str(), mode), 0);
    files_.push_back(path);
    return path;
  }
  std::string raw() const {
    const auto b = key_bytes();
    return std::string(reinterpret_cast<const char*>(b.data()), b.size());
  }
  // The error must be one line naming the file and must not contain the key in any form.
  void expect_clean_error(const std::string& error, const std::string& path) {
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_NE(error.find(path), std::string::npos) << error;
    EXPECT_EQ(error.find(key_hex()), std::string::npos);
    EXPECT_EQ(error.find(key_hex().substr(0, 16)), std::string::npos);
    EXPECT_EQ(error.find(raw().substr(0, 8)), std::string::npos);
  }

  std::string dir_;
  std::vector<std::string> files_;
};

TEST_F(KeyFile, LoadsThirtyTwoRawBytes) {
  const std::string path = write("raw.key", raw(), 0600);
  FleetKey key;
  std::string error;
  ASSERT_EQ(load_key_file(path, key, error), KeyFileStatus::kOk) << error;
  EXPECT_TRUE(key.loaded());
  EXPECT_EQ(std::memcmp(key.bytes(), key_bytes().data(), kKeyBytes), 0);
  EXPECT_TRUE(error.empty());
}

TEST_F(KeyFile, LoadsSixtyFourHexDigitsWithOrWithoutANewline) {
  for (const std::string& content : {key_hex(), key_hex() + "\n", key_hex(true)}) {
    const std::string path = write("hex" + std::to_string(files_.size()) + ".key", content, 0400);
    FleetKey key;
    std::string error;
    ASSERT_EQ(load_key_file(path, key, error), KeyFileStatus::kOk) << error;
    EXPECT_EQ(std::memcmp(key.bytes(), key_bytes().data(), kKeyBytes), 0);
  }
}

TEST_F(KeyFile, RefusesAFileGroupOrOthersMayAccess) {
  // st_mode is checked, not access(2): the refusal holds for root too.
  for (mode_t mode : {mode_t{0640}, mode_t{0604}, mode_t{0620}, mode_t{0602}, mode_t{0644}, mode_t{0610}}) {
    const std::string path = write("mode" + std::to_string(mode) + ".key", raw(), mode);
    FleetKey key(key_bytes().data());
    key.wipe();
    std::string error;
    EXPECT_EQ(load_key_file(path, key, error), KeyFileStatus::kBadPermissions) << std::oct << mode;
    expect_clean_error(error, path);
    char octal[8];
    std::snprintf(octal, sizeof octal, "%04o", static_cast<unsigned>(mode));
    EXPECT_NE(error.find(octal), std::string::npos) << error;
    EXPECT_NE(error.find("chmod 600"), std::string::npos) << error;
    EXPECT_FALSE(key.loaded());
  }
}

TEST_F(KeyFile, RefusesWhatIsNotARegularFile) {
  FleetKey key;
  std::string error;
  EXPECT_EQ(load_key_file(dir_, key, error), KeyFileStatus::kNotRegular);
  expect_clean_error(error, dir_);
  const std::string fifo = dir_ + "/fifo.key";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  files_.push_back(fifo);
  EXPECT_EQ(load_key_file(fifo, key, error), KeyFileStatus::kNotRegular) << "must not wait for a writer";
  EXPECT_EQ(load_key_file("/dev/null", key, error), KeyFileStatus::kNotRegular);
  EXPECT_FALSE(key.loaded());
}

TEST_F(KeyFile, RefusesTheWrongSize) {
  for (const std::string& content :
       {std::string(), raw().substr(0, 31), raw() + "x", key_hex().substr(0, 63), key_hex() + "\n\n", raw() + raw() + raw()}) {
    const std::string path = write("size" + std::to_string(files_.size()) + ".key", content, 0600);
    FleetKey key;
    std::string error;
    EXPECT_EQ(load_key_file(path, key, error), KeyFileStatus::kWrongSize) << content.size();
    expect_clean_error(error, path);
    EXPECT_NE(error.find(std::to_string(content.size()) + " bytes"), std::string::npos) << error;
  }
}

TEST_F(KeyFile, RefusesSixtyFourCharactersThatAreNotHex) {
  std::string not_hex = key_hex();
  not_hex[17] = 'g';
  std::string spaced = key_hex();
  spaced[0] = ' ';
  for (const std::string& content : {not_hex, spaced, key_hex() + "x", std::string(64, '\0')}) {
    const std::string path = write("content" + std::to_string(files_.size()) + ".key", content, 0600);
    FleetKey key;
    std::string error;
    EXPECT_EQ(load_key_file(path, key, error), KeyFileStatus::kBadContent);
    expect_clean_error(error, path);
  }
}

TEST_F(KeyFile, RefusesAMissingFileAndKeepsTheKeyItHad) {
  const std::array<std::uint8_t, kKeyBytes> before{1, 2, 3};
  FleetKey key(before.data());
  std::string error;
  const std::string path = dir_ + "/missing.key";
  EXPECT_EQ(load_key_file(path, key, error), KeyFileStatus::kUnreadable);
  expect_clean_error(error, path);
  EXPECT_NE(error.find("No such file"), std::string::npos) << error;
  EXPECT_TRUE(key.loaded());
  EXPECT_EQ(std::memcmp(key.bytes(), before.data(), kKeyBytes), 0);
}

// Root reads a mode-000 file anyway, so as root the check runs in a child that has dropped to
// the unprivileged uid/gid 65534 (the st_mode checks above hold for root as they are).
TEST_F(KeyFile, RefusesAFileItCannotRead) {
  const std::string path = write("noread.key", raw(), 0000);
  const auto check = [&]() {
    FleetKey key;
    std::string error;
    const KeyFileStatus s = load_key_file(path, key, error);
    const bool clean = error.find('\n') == std::string::npos && error.find(path) != std::string::npos &&
                       error.find("Permission denied") != std::string::npos;
    return s == KeyFileStatus::kUnreadable && clean && !key.loaded();
  };
  if (::geteuid() != 0) {
    EXPECT_TRUE(check());
    return;
  }
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(77);
    ::_exit(check() ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 77) GTEST_SKIP() << "cannot drop root privileges here";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "an unprivileged process was not refused with kUnreadable";
}

TEST_F(KeyFile, ErrorsStayOnOneLineWhateverThePath) {
  const std::string odd = dir_ + "/new\nline\x01.key";
  FleetKey key;
  std::string error;
  EXPECT_EQ(load_key_file(odd, key, error), KeyFileStatus::kUnreadable);
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_NE(error.find("new\\x0Aline\\x01.key"), std::string::npos) << error;
}

TEST_F(KeyFile, StatusValuesArePinned) {
  EXPECT_EQ(static_cast<int>(KeyFileStatus::kOk), 0);
  EXPECT_EQ(static_cast<int>(KeyFileStatus::kUnreadable), 1);
  EXPECT_EQ(static_cast<int>(KeyFileStatus::kNotRegular), 2);
  EXPECT_EQ(static_cast<int>(KeyFileStatus::kBadPermissions), 3);
  EXPECT_EQ(static_cast<int>(KeyFileStatus::kWrongSize), 4);
  EXPECT_EQ(static_cast<int>(KeyFileStatus::kBadContent), 5);
}

}  // namespace key_file_tests
}  // namespace usv::link
