// A small RAII layer over the HDF5 C API for the Statismo reader and writer
// (StatismoReader.cxx, StatismoWriter.cxx). Private to io/, not part of the core API.
#pragma once

#include "Mesh.h" // InputError

#include <hdf5.h>

#include <string>
#include <utility>

namespace ligament
{
namespace hdf5
{

class Handle
{
public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer)
    : Id(id)
    , Close(closer)
  {
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept
    : Id(o.Id)
    , Close(o.Close)
  {
    o.Id = -1;
  }
  Handle& operator=(Handle&& o) noexcept
  {
    if (this != &o)
    {
      reset();
      Id = o.Id;
      Close = o.Close;
      o.Id = -1;
    }
    return *this;
  }
  ~Handle() { reset(); }
  void reset()
  {
    if (Id >= 0 && Close)
    {
      Close(Id);
    }
    Id = -1;
  }
  hid_t get() const { return Id; }
  explicit operator bool() const { return Id >= 0; }

private:
  hid_t Id = -1;
  Closer Close = nullptr;
};

/// Silences HDF5's automatic error printing for the scope (and restores what was set: the
/// library is shared with VTK's own HDF5 readers in the same process).
class QuietHDF5
{
public:
  QuietHDF5()
  {
    H5Eget_auto2(H5E_DEFAULT, &Func, &Data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHDF5() { H5Eset_auto2(H5E_DEFAULT, Func, Data); }
  QuietHDF5(const QuietHDF5&) = delete;
  QuietHDF5& operator=(const QuietHDF5&) = delete;

private:
  H5E_auto2_t Func = nullptr;
  void* Data = nullptr;
};

/// The most specific message of HDF5's current error stack (then cleared).
inline std::string hdf5Detail()
{
  std::vector<std::string> messages;
  H5Ewalk2(
    H5E_DEFAULT, H5E_WALK_DOWNWARD,
    [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
      if (e && e->desc)
      {
        static_cast<std::vector<std::string>*>(data)->push_back(e->desc);
      }
      return 0;
    },
    &messages);
  H5Eclear2(H5E_DEFAULT);
  return messages.empty() ? std::string() : messages.back();
}

inline Handle group(hid_t g) { return Handle(g, H5Gclose); }
inline Handle dataset(hid_t d) { return Handle(d, H5Dclose); }
inline Handle space(hid_t s) { return Handle(s, H5Sclose); }
inline Handle type(hid_t t) { return Handle(t, H5Tclose); }
inline Handle attribute(hid_t a) { return Handle(a, H5Aclose); }
inline Handle plist(hid_t p) { return Handle(p, H5Pclose); }

} // namespace hdf5
} // namespace ligament
