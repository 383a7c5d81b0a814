// Files that readers never see half-written: the content goes to a temporary file in the
// target's folder (hidden: ".<name>.tmp-XXXXXX"), which is flushed to disk and then renamed
// over the target. Used by every writer of the core (FE files, shape models, landmark files).
#pragma once

#include <cstdio>
#include <functional>
#include <string>

namespace ligament
{

/// The temporary file of one atomic write; removed on destruction unless committed. For
/// writers that open the file by name (HDF5); the others use writeFileAtomically.
class AtomicFile
{
public:
  /// Creates the temporary file next to `path`. Throws InputError naming `what` for an empty
  /// path, a missing folder, a path that is a folder, or a folder it cannot create files in.
  AtomicFile(const std::string& path, const std::string& what);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& temporaryPath() const { return Temporary; }

  /// Flushes the temporary file to disk, gives it the permissions of a new file (0666 less
  /// the umask) and renames it over the target. Throws InputError when that fails.
  void commit();

private:
  std::string Target, Temporary, What;
};

/// Writes `path` through `body` (a buffered stdio stream on the temporary file) atomically.
/// Throws InputError naming `what` as AtomicFile does and when writing fails (disk full);
/// what `body` throws propagates, and then nothing is written.
void writeFileAtomically(
  const std::string& path, const std::string& what, const std::function<void(std::FILE*)>& body);

/// `text` as the whole content of `path`, atomically (see writeFileAtomically).
void writeTextAtomically(const std::string& path, const std::string& what, const std::string& text);

} // namespace ligament
