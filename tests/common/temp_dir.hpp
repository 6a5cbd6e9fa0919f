#pragma once
// A fresh temporary folder for one test, removed when the object goes out of scope. ctest runs every
// test case in its own process, possibly in parallel (ctest -j), and several worktrees may run the
// suite at once: a fixed name under the temporary directory lets them overwrite each other's files.
// The folder is mkdtemp(<TMPDIR>/plv_<Suite>.<Test>_<pid>_XXXXXX): unique by construction, and its
// name says which test left it if a crash prevents the removal.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace plv::test {

class TempDir {
 public:
  TempDir() {
    std::string base = ::testing::TempDir();  // TEST_TMPDIR, TMPDIR or /tmp/, with a trailing '/'
    if (base.empty() || base.back() != '/') base += '/';
    std::string name = "plv_";
    if (const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info()) {
      name += std::string(t->test_suite_name()) + "." + t->name();
    }
    for (char& c : name) {
      if (c == '/') c = '_';  // parameterized tests: "Suite/Param"
    }
    std::vector<char> tmpl(base.begin(), base.end());
    const std::string tail = name + "_" + std::to_string(::getpid()) + "_XXXXXX";
    tmpl.insert(tmpl.end(), tail.begin(), tail.end());
    tmpl.push_back('\0');
    if (::mkdtemp(tmpl.data()) == nullptr) {
      ADD_FAILURE() << "mkdtemp(" << tmpl.data() << ") failed";
      return;
    }
    path_ = tmpl.data();
  }
  ~TempDir() {
    if (path_.empty()) return;
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// The folder, without a trailing '/'; empty when it could not be created (the test has failed).
  const std::string& path() const { return path_; }
  /// path() + "/" + relative.
  std::string file(const std::string& relative) const { return path_ + "/" + relative; }

 private:
  std::string path_;
};

}  // namespace plv::test
