// Scratch files for the daemon's file-handling tests.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace orientd::test {

// A fresh, empty directory under the test's temporary directory.
inline std::string temp_dir(const char* name) {
  const std::string d = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The first line of a file: what a test checks was not overwritten.
inline std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

}  // namespace orientd::test
