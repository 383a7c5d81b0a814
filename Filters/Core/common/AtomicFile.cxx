#include "AtomicFile.h"

#include "Mesh.h" // InputError

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace ligament
{

AtomicFile::AtomicFile(const std::string& path, const std::string& what)
  : Target(path)
  , What(what)
{
  namespace fs = std::filesystem;
  if (path.empty())
  {
    throw InputError(what + ": no file name given; set FileName");
  }
  const fs::path target(path);
  fs::path folder = target.parent_path();
  if (folder.empty())
  {
    folder = ".";
  }
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
  {
    throw InputError(what + ": cannot create a temporary file for '" + path + "': the folder '" +
      folder.string() + "' does not exist; create it or choose another folder");
  }
  if (fs::is_directory(target, ec))
  {
    throw InputError(what + ": cannot write '" + path + "': it is a folder; give a file name");
  }
  const std::string pattern =
    (folder / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
  {
    throw InputError(what + ": cannot create a temporary file in the folder '" +
      folder.string() + "' (" + std::strerror(errno) +
      "); check that it is writable or choose another folder");
  }
  ::close(fd);
  Temporary = name.data();
}

AtomicFile::~AtomicFile()
{
  if (!Temporary.empty())
  {
    ::unlink(Temporary.c_str());
  }
}

void AtomicFile::commit()
{
  // The data on disk before the rename makes them visible under the final name.
  const int fd = ::open(Temporary.c_str(), O_RDONLY);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  const int err = errno;
  if (fd >= 0)
  {
    ::close(fd);
  }
  if (!synced)
  {
    throw InputError(What + ": writing '" + Target + "' failed (" + std::strerror(err) +
      "); is the disk full?");
  }
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(Temporary.c_str(), 0666 & ~mask); // mkstemp makes 0600 files
  if (std::rename(Temporary.c_str(), Target.c_str()) != 0)
  {
    throw InputError(What + ": cannot rename the temporary file over '" + Target + "' (" +
      std::strerror(errno) + "); check the permissions of the file and folder");
  }
  Temporary.clear();
}

void writeFileAtomically(
  const std::string& path, const std::string& what, const std::function<void(std::FILE*)>& body)
{
  AtomicFile file(path, what);
  std::FILE* f = std::fopen(file.temporaryPath().c_str(), "w");
  if (!f)
  {
    throw InputError(what + ": cannot open the temporary file for '" + path + "' (" +
      std::strerror(errno) + ")");
  }
  std::vector<char> buffer(1 << 20);
  std::setvbuf(f, buffer.data(), _IOFBF, buffer.size());
  try
  {
    body(f);
  }
  catch (...)
  {
    std::fclose(f);
    throw;
  }
  const bool failed = std::fflush(f) != 0 || std::ferror(f);
  const int err = errno;
  if (std::fclose(f) != 0 || failed)
  {
    throw InputError(what + ": writing '" + path + "' failed (" + std::strerror(err) +
      "); is the disk full?");
  }
  file.commit();
}

void writeTextAtomically(const std::string& path, const std::string& what, const std::string& text)
{
  writeFileAtomically(path, what, [&](std::FILE* f) {
    if (!text.empty())
    {
      std::fwrite(text.data(), 1, text.size(), f);
    }
  });
}

} // namespace ligament
