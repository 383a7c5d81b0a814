// Shared pieces of the libFuzzer targets (Testing/Fuzz, docs/Robustness.md): a private temporary
// folder per process for the files the parsers read and the writers write, and the rule that
// the only exception a parser may throw on bad bytes is InputError (a message for the user);
// anything else (a crash, a sanitizer report, another exception) is a finding.
#pragma once

#include "Mesh.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace ligament
{
namespace fuzz
{

/// A folder for this process, removed at exit.
inline const std::filesystem::path& workDir()
{
  static const std::filesystem::path dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::filesystem::path p = std::filesystem::path(base && *base ? base : "/tmp") /
      ("ligament-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(workDir(), ec);
    });
    return p;
  }();
  return dir;
}

/// Writes the bytes to <workDir>/<name> and returns the path.
inline std::string writeFile(const std::string& name, const std::uint8_t* data, std::size_t size)
{
  const std::string path = (workDir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Number of entries in workDir() (the no-partial-output checks).
inline std::size_t filesInWorkDir()
{
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(workDir()))
    ++n;
  return n;
}

/// A failed property: print it and abort, so that libFuzzer saves the input.
[[noreturn]] inline void finding(const std::string& what)
{
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

} // namespace fuzz
} // namespace ligament
