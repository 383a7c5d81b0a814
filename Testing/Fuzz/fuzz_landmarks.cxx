// libFuzzer target for one landmark file format of LandmarkIO (Slicer .mrk.json / .fcsv,
// Scalismo .json, MeshLab .pp, CSV): built once per format, LIGAMENT_FUZZ_EXTENSION says
// which (Testing/Fuzz/CMakeLists.txt). The bytes are written to a file with that extension
// and read with readLandmarks. Properties checked:
//   - bad bytes end in InputError only (no crash, no sanitizer report, no other exception);
//   - a file that reads is valid (validateLandmarks) and round-trips exactly: written back in
//     the same format and read again it gives the same labels and bit-identical positions;
//   - a failed write leaves no file behind.
#include "LandmarkIO.h"
#include "fuzz_common.h"

#include <cstring>
#include <exception>

using namespace ligament;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string ext = LIGAMENT_FUZZ_EXTENSION;
  const std::string in = fuzz::writeFile("input" + ext, data, size);
  std::vector<Landmark> first;
  try
  {
    first = readLandmarks(in);
  }
  catch (const InputError&)
  {
    return 0; // rejected with a message: the expected outcome for most inputs
  }
  catch (const std::exception& e)
  {
    fuzz::finding(std::string("readLandmarks threw a non-InputError exception: ") + e.what());
  }
  try
  {
    validateLandmarks(first, "fuzzed landmarks");
  }
  catch (const InputError& e)
  {
    fuzz::finding(std::string("readLandmarks returned landmarks that do not validate: ") + e.what());
  }

  const std::string out = (fuzz::workDir() / ("roundtrip" + ext)).string();
  try
  {
    writeLandmarks(out, first);
  }
  catch (const InputError& e)
  {
    // Allowed only with nothing left behind (e.g. a label JSON cannot encode).
    std::filesystem::remove(in);
    if (fuzz::filesInWorkDir() != 0)
      fuzz::finding(std::string("failed write left a file behind: ") + e.what());
    return 0;
  }
  catch (const std::exception& e)
  {
    fuzz::finding(std::string("writeLandmarks threw a non-InputError exception: ") + e.what());
  }
  std::vector<Landmark> second;
  try
  {
    second = readLandmarks(out);
  }
  catch (const std::exception& e)
  {
    fuzz::finding(std::string("a written landmark file does not read back: ") + e.what());
  }
  if (second.size() != first.size())
    fuzz::finding("round trip changed the number of landmarks");
  for (std::size_t i = 0; i < first.size(); ++i)
  {
    if (second[i].label != first[i].label)
      fuzz::finding("round trip changed label '" + first[i].label + "' to '" + second[i].label + "'");
    for (int k = 0; k < 3; ++k)
      if (!(second[i].position[k] == first[i].position[k]))
        fuzz::finding("round trip changed a coordinate of '" + first[i].label + "'");
  }
  std::filesystem::remove(out);
  return 0;
}
