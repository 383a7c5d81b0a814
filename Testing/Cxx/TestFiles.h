// Shared by the C++ tests that write files: a temporary folder per test file (removed at
// exit) and whole-file reads and writes.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

namespace ligament
{
namespace testing
{

/// A folder "<name>_XXXXXX" in GoogleTest's temporary folder, made on the first call for
/// `name` and removed at exit (the paths live on the heap, so they outlive static destruction).
inline const std::string& tempFolder(const std::string& name)
{
  static auto* folders = new std::map<std::string, std::string>();
  auto it = folders->find(name);
  if (it == folders->end())
  {
    std::string t = ::testing::TempDir() + name + "_XXXXXX";
    std::vector<char> b(t.begin(), t.end());
    b.push_back('\0');
    if (!mkdtemp(b.data()))
    {
      std::abort();
    }
    if (folders->empty())
    {
      std::atexit([] {
        for (const auto& f : *folders)
        {
          std::filesystem::remove_all(f.second);
        }
      });
    }
    it = folders->emplace(name, std::string(b.data())).first;
  }
  return it->second;
}

/// The whole content of a file ("" when it cannot be read).
inline std::string bytes(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

/// Replaces the content of a file.
inline void writeBytes(const std::string& path, const std::string& b)
{
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << b;
}

} // namespace testing
} // namespace ligament
