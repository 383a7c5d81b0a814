// Landmark files (LandmarkIO): round trips for every format, files as Slicer, MeshLab and
// Scalismo write them, and error cases.
#include "LandmarkIO.h"

#include "TestFiles.h"
#include "TestMeshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <dirent.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <unistd.h>

using namespace ligament;
using ligament::testing::bytes;
using ligament::testing::messageOf;
using ligament::testing::writeBytes;

namespace
{

std::string tempDir() { return ligament::testing::tempFolder("landmark_io"); }

std::string tmp(const std::string& name) { return tempDir() + "/" + name; }

std::vector<Landmark> sample()
{
  return {
    { "CBP_R", Vec3(12.5, -3.25, 100.0) },
    { "CBD_R", Vec3(1.0 / 3.0, 2.0 / 3.0, -0.1) },
    { "label with spaces", Vec3(1e-7, -123456.78901234567, 0.30000000000000004) },
    { "comma, \"quoted\" & <xml>", Vec3(-0.0, 5e-300, 1.7976931348623157e308) },
    { "Ulna_1", Vec3(std::nextafter(1.0, 2.0), 9.999999999999998, -7.0) },
  };
}

const char* const kExtensions[] = { ".mrk.json", ".fcsv", ".json", ".pp", ".csv" };

} // namespace

TEST(LandmarkIO, FormatFromExtension)
{
  EXPECT_EQ(landmarkFormatFromPath("a/b.mrk.json"), LandmarkFormat::SlicerJson);
  EXPECT_EQ(landmarkFormatFromPath("B.MRK.JSON"), LandmarkFormat::SlicerJson);
  EXPECT_EQ(landmarkFormatFromPath("x.fcsv"), LandmarkFormat::SlicerFcsv);
  EXPECT_EQ(landmarkFormatFromPath("x.landmarks.json"), LandmarkFormat::ScalismoJson);
  EXPECT_EQ(landmarkFormatFromPath("x.pp"), LandmarkFormat::MeshLabPP);
  EXPECT_EQ(landmarkFormatFromPath("x.CSV"), LandmarkFormat::Csv);
  const std::string msg = messageOf([] { landmarkFormatFromPath("x.txt"); });
  EXPECT_NE(msg.find("x.txt"), std::string::npos) << msg;
  EXPECT_NE(msg.find(".mrk.json"), std::string::npos) << msg;
  EXPECT_THROW(readLandmarks(tmp("none.vtp")), InputError);
  EXPECT_THROW(writeLandmarks(tmp("out.xyz"), sample()), InputError);
}

TEST(LandmarkIO, FormatExactRoundTrips)
{
  for (double v : { 0.1, 1.0 / 3.0, -123456.78901234567, 5e-324, 1.7976931348623157e308, 0.0,
         -0.0, 1e16, 100.0 })
  {
    const std::string s = formatExact(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
  EXPECT_EQ(formatExact(0.1), "0.1");
}

TEST(LandmarkIO, RoundTripEveryFormat)
{
  const std::vector<Landmark> in = sample();
  for (const char* ext : kExtensions)
  {
    const std::string path = tmp(std::string("round") + ext);
    writeLandmarks(path, in);
    const std::vector<Landmark> out = readLandmarks(path);
    ASSERT_EQ(out.size(), in.size()) << ext;
    for (std::size_t i = 0; i < in.size(); ++i)
    {
      EXPECT_EQ(out[i].label, in[i].label) << ext;
      for (int d = 0; d < 3; ++d)
      {
        // bit-identical doubles, so identical to the last printed digit
        EXPECT_EQ(out[i].position[d], in[i].position[d]) << ext << " " << in[i].label << " " << d;
        EXPECT_EQ(std::signbit(out[i].position[d]), std::signbit(in[i].position[d])) << ext;
      }
    }
    // writing what was read gives the same bytes
    const std::string again = tmp(std::string("again") + ext);
    writeLandmarks(again, out);
    EXPECT_EQ(bytes(path), bytes(again)) << ext;
  }
}

TEST(LandmarkIO, WritesAtomicallyAndLeavesNoTemporaryFiles)
{
  const std::string dir = tmp("atomic");
  std::filesystem::create_directory(dir);
  writeBytes(dir + "/keep.csv", "label,x,y,z\nA,1,2,3\n");
  // a refused write leaves the old file untouched
  std::vector<Landmark> bad = sample();
  bad[1].label = bad[0].label;
  EXPECT_THROW(writeLandmarks(dir + "/keep.csv", bad), InputError);
  EXPECT_EQ(bytes(dir + "/keep.csv"), "label,x,y,z\nA,1,2,3\n");
  for (const char* ext : kExtensions)
  {
    writeLandmarks(dir + "/f" + ext, sample());
  }
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
  {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
    ++files;
  }
  EXPECT_EQ(files, 6);
  const std::string msg =
    messageOf([&] { writeLandmarks(tmp("no/such/folder/x.csv"), sample()); });
  EXPECT_NE(msg.find("temporary file"), std::string::npos) << msg;
}

TEST(LandmarkIO, SlicerMarkupsJsonAsSlicerWritesIt)
{
  // Slicer 5.x point list (trimmed display section), LPS.
  const std::string path = tmp("slicer.mrk.json");
  writeBytes(path, R"({
    "@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#",
    "markups": [
        {
            "type": "Fiducial",
            "coordinateSystem": "LPS",
            "coordinateUnits": "mm",
            "locked": false,
            "fixedNumberOfControlPoints": false,
            "labelFormat": "%N-%d",
            "lastUsedControlPointNumber": 2,
            "controlPoints": [
                {
                    "id": "1",
                    "label": "F-1",
                    "description": "",
                    "associatedNodeID": "vtkMRMLModelNode4",
                    "position": [-53.388409961685827, -73.33572796934868, 0.0],
                    "orientation": [-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0],
                    "selected": true,
                    "locked": false,
                    "visibility": true,
                    "positionStatus": "defined"
                },
                {
                    "id": "2",
                    "label": "F-2 \u00e9",
                    "description": "",
                    "associatedNodeID": "",
                    "position": [49.8682950191571, -88.58955938697324, 1e2],
                    "orientation": [-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0],
                    "selected": true,
                    "locked": false,
                    "visibility": true,
                    "positionStatus": "defined"
                }
            ],
            "measurements": [],
            "display": {"visibility": true, "opacity": 1.0, "color": [0.4, 1.0, 1.0],
                "glyphType": "Sphere3D", "textScale": 3.0}
        }
    ]
}
)");
  const auto l = readLandmarks(path);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].label, "F-1");
  EXPECT_EQ(l[1].label, "F-2 \xc3\xa9");
  EXPECT_EQ(l[0].position, Vec3(-53.388409961685827, -73.33572796934868, 0.0));
  EXPECT_EQ(l[1].position, Vec3(49.8682950191571, -88.58955938697324, 100.0));

  // The same in RAS (older Slicer): x and y negated into the mesh frame (LPS).
  writeBytes(tmp("ras.mrk.json"),
    R"({"markups": [{"type": "Fiducial", "coordinateSystem": "RAS", "controlPoints": [
    { "label": "F-1", "position": [53.388409961685827, 73.33572796934868, 0.0] }]}]})");
  const auto r = readLandmarks(tmp("ras.mrk.json"));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].position, l[0].position);
  // no coordinateSystem: the schema's default, LPS
  writeBytes(tmp("nocs.mrk.json"),
    R"({"markups": [{"controlPoints": [{"label": "A", "position": [1, 2, 3]}]}]})");
  EXPECT_EQ(readLandmarks(tmp("nocs.mrk.json"))[0].position, Vec3(1, 2, 3));
  // written files state LPS and mm
  writeLandmarks(tmp("w.mrk.json"), r);
  const std::string text = bytes(tmp("w.mrk.json"));
  EXPECT_NE(text.find("\"coordinateSystem\": \"LPS\""), std::string::npos);
  EXPECT_NE(text.find("\"coordinateUnits\": \"mm\""), std::string::npos);
  EXPECT_NE(text.find("\"controlPoints\""), std::string::npos);
}

TEST(LandmarkIO, SlicerFcsvAsSlicerWritesIt)
{
  const std::string path = tmp("slicer.fcsv");
  writeBytes(path,
    "# Markups fiducial file version = 4.11\n"
    "# CoordinateSystem = LPS\n"
    "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
    "vtkMRMLMarkupsFiducialNode_0,-10.5,20.25,30,0,0,0,1,1,1,0,F-1,,vtkMRMLModelNode4\n"
    "vtkMRMLMarkupsFiducialNode_1,1.5e1,-2,3.125,0,0,0,1,1,1,0,F-2,\"a, description\",\n");
  const auto l = readLandmarks(path);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].label, "F-1");
  EXPECT_EQ(l[0].position, Vec3(-10.5, 20.25, 30));
  EXPECT_EQ(l[1].label, "F-2");
  EXPECT_EQ(l[1].position, Vec3(15, -2, 3.125));

  // Slicer 4.10 files: CoordinateSystem = 0 (RAS), CRLF line ends
  writeBytes(tmp("ras.fcsv"),
    "# Markups fiducial file version = 4.10\r\n# CoordinateSystem = 0\r\n"
    "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\r\n"
    "vtkMRMLMarkupsFiducialNode_0,10.5,-20.25,30,0,0,0,1,1,1,0,F-1,,\r\n");
  EXPECT_EQ(readLandmarks(tmp("ras.fcsv"))[0].position, Vec3(-10.5, 20.25, 30));
  writeBytes(tmp("ras2.fcsv"),
    "# Markups fiducial file version = 4.11\n# CoordinateSystem = RAS\n"
    "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
    "1,10.5,-20.25,30,0,0,0,1,1,1,0,F-1,,\n");
  EXPECT_EQ(readLandmarks(tmp("ras2.fcsv"))[0].position, Vec3(-10.5, 20.25, 30));
  writeBytes(tmp("badcs.fcsv"),
    "# Markups fiducial file version = 4.11\n# CoordinateSystem = IJK\n1,1,2,3,0,0,0,1,1,1,0,A,,\n");
  const std::string msg = messageOf([&] { readLandmarks(tmp("badcs.fcsv")); });
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("IJK"), std::string::npos) << msg;
  writeBytes(tmp("noversion.fcsv"), "1,1,2,3,0,0,0,1,1,1,0,A,,\n");
  EXPECT_NE(messageOf([&] { readLandmarks(tmp("noversion.fcsv")); }).find("version"),
    std::string::npos);
}

TEST(LandmarkIO, ScalismoJsonAsScalismoWritesIt)
{
  const std::string path = tmp("scalismo.json");
  writeBytes(path, R"([ {
  "coordinates" : [ 12.047, -31.3, 4.5e-1 ],
  "id" : "radius_styloid",
  "uncertainty" : {
    "mean" : [ 0.0, 0.0, 0.0 ],
    "cov" : [ [ 1.0, 0.0, 0.0 ], [ 0.0, 1.0, 0.0 ], [ 0.0, 0.0, 1.0 ] ]
  }
}, {
  "coordinates" : [ 1.0, 2.0, 3.0 ],
  "id" : "ulna_head"
} ])");
  const auto l = readLandmarks(path);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].label, "radius_styloid");
  EXPECT_EQ(l[0].position, Vec3(12.047, -31.3, 0.45));
  EXPECT_EQ(l[1].label, "ulna_head");
  EXPECT_TRUE(isLandmarkFile(path));
  // other JSON files are not claimed (the reader factory asks isLandmarkFile)
  writeBytes(tmp("other.json"), R"({"ligaments": [{"name": "CB"}]})");
  EXPECT_FALSE(isLandmarkFile(tmp("other.json")));
  EXPECT_FALSE(isLandmarkFile(tmp("missing.json")));
}

TEST(LandmarkIO, MeshLabPickedPointsAsMeshLabWritesThem)
{
  const std::string path = tmp("meshlab.pp");
  writeBytes(path, R"(<!DOCTYPE PickedPoints>
<PickedPoints>
 <DocumentData>
  <DateTime time="14:03:11" date="2024-05-02"/>
  <User name="someone"/>
  <DataFileName name="radius.ply"/>
  <templateName name=""/>
 </DocumentData>
 <point x="-1.25" y="2.5" z="33.125" active="1" name="0"/>
 <!-- a comment -->
 <point x="4" y="5e-1" z="-6" active="0" name="unticked"/>
 <point active="1" name="tip &amp; &lt;head&gt;" x="7" y="8" z="9"/>
</PickedPoints>
)");
  const auto l = readLandmarks(path);
  ASSERT_EQ(l.size(), 2u); // the inactive point is skipped
  EXPECT_EQ(l[0].label, "0");
  EXPECT_EQ(l[0].position, Vec3(-1.25, 2.5, 33.125));
  EXPECT_EQ(l[1].label, "tip & <head>");
  EXPECT_EQ(l[1].position, Vec3(7, 8, 9));
}

TEST(LandmarkIO, CsvAsTheDemoWritesIt)
{
  const std::string path = tmp("plain.csv");
  writeBytes(path, "label,x,y,z\nCBP_R, 1.5 ,-2,3e1\n\n\"B, 2\",4,5,6\n");
  const auto l = readLandmarks(path);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].label, "CBP_R");
  EXPECT_EQ(l[0].position, Vec3(1.5, -2, 30));
  EXPECT_EQ(l[1].label, "B, 2");
}

TEST(LandmarkIO, ErrorsNameTheFileAndThePlace)
{
  struct Case
  {
    const char* name;
    const char* text;
    const char* expect; ///< part of the message
  };
  const Case cases[] = {
    { "empty.csv", "", "is empty" },
    { "blank.mrk.json", "  \n", "is empty" },
    { "noheader.csv", "A,1,2,3\n", "header label,x,y,z" },
    { "fields.csv", "label,x,y,z\nA,1,2\n", "line 2: 3 fields" },
    { "word.csv", "label,x,y,z\nA,1,two,3\n", "line 2 field y: 'two' is not a number" },
    { "nan.csv", "label,x,y,z\nA,1,2,3\nB,nan,2,3\n", "line 3 field x: coordinate is NaN" },
    { "inf.csv", "label,x,y,z\nA,inf,2,3\n", "not a number" },
    { "huge.csv", "label,x,y,z\nA,1e999,2,3\n", "out of range" },
    { "dup.csv", "label,x,y,z\nA,1,2,3\nA,4,5,6\n", "'A' appears more than once" },
    { "nolabel.csv", "label,x,y,z\n,1,2,3\n", "empty label" },
    { "quote.csv", "label,x,y,z\n\"A,1,2,3\n", "unterminated quote" },
    { "header.csv", "label,x,y,z\n", "holds no landmarks" },
    { "trunc.mrk.json",
      R"({"markups": [{"coordinateSystem": "LPS", "controlPoints": [{"label": "A", "position": [1, 2)",
      "truncated" },
    { "nan.mrk.json", R"({"markups": [{"controlPoints": [{"label": "A", "position": [NaN, 2, 3]}]}]})",
      "NaN" },
    { "str.mrk.json", R"({"markups": [{"controlPoints": [{"label": "A", "position": ["1", 2, 3]}]}]})",
      "position[0] ('A') is not a number" },
    { "nopos.mrk.json", R"({"markups": [{"controlPoints": [{"label": "A"}]}]})",
      "has no \"position\"" },
    { "nomarkups.mrk.json", R"({"something": []})", "no \"markups\" array" },
    { "units.mrk.json",
      R"({"markups": [{"coordinateUnits": "um", "controlPoints": [{"label": "A", "position": [1, 2, 3]}]}]})",
      "coordinateUnits" },
    { "dup.mrk.json",
      R"({"markups": [{"controlPoints": [{"label": "A", "position": [1, 2, 3]}, {"label": "A", "position": [1, 2, 3]}]}]})",
      "appears more than once" },
    { "trunc.json", R"([{"id": "A", "coordinates": [1, 2, 3]}, {"id": "B", "coord)", "landmark file" },
    { "nan.json", R"([{"id": "A", "coordinates": [nan, 2, 3]}])", "NaN" },
    { "missing.json", R"([{"id": "A"}])", "lacks \"id\" or \"coordinates\"" },
    { "dup.json", R"([{"id": "A", "coordinates": [1, 2, 3]}, {"id": "A", "coordinates": [1, 2, 3]}])",
      "appears more than once" },
    { "trunc.pp", "<PickedPoints>\n <point x=\"1\" y=\"2\" z=\"3\" name=\"A\"/>\n", "invalid XML" },
    { "mismatch.pp", "<PickedPoints><point x=\"1\" y=\"2\" z=\"3\" name=\"A\"></PickedPoints>",
      "closes <point>" },
    { "root.pp", "<Points><point x=\"1\" y=\"2\" z=\"3\" name=\"A\"/></Points>", "expected <PickedPoints>" },
    { "noz.pp", "<PickedPoints>\n<point x=\"1\" y=\"2\" name=\"A\"/></PickedPoints>",
      "line 2 <point> ('A') has no z attribute" },
    { "nan.pp", "<PickedPoints><point x=\"nan\" y=\"2\" z=\"3\" name=\"A\"/></PickedPoints>", "NaN" },
    { "noname.pp", "<PickedPoints><point x=\"1\" y=\"2\" z=\"3\"/></PickedPoints>", "no name" },
    { "fields.fcsv",
      "# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
      "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n1,2,3\n",
      "line 4: 3 fields" },
  };
  for (const Case& c : cases)
  {
    const std::string path = tmp(c.name);
    writeBytes(path, c.text);
    const std::string msg = messageOf([&] { readLandmarks(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
    EXPECT_FALSE(isLandmarkFile(path)) << c.name;
  }
  EXPECT_NE(messageOf([] { readLandmarks(tmp("nothere.csv")); }).find("not found"), std::string::npos);
}

TEST(LandmarkIO, WritingRefusesInvalidLandmarks)
{
  std::vector<Landmark> l = sample();
  l[2].position[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(messageOf([&] { writeLandmarks(tmp("refused_nan.csv"), l); }).find("NaN"), std::string::npos);
  l = sample();
  l[3].label = "";
  EXPECT_NE(messageOf([&] { writeLandmarks(tmp("e.fcsv"), l); }).find("empty label"), std::string::npos);
  l = sample();
  l[3].label = "two\nlines";
  EXPECT_NE(messageOf([&] { writeLandmarks(tmp("e.pp"), l); }).find("control character"),
    std::string::npos);
  l = sample();
  l[3].label = " padded";
  EXPECT_NE(messageOf([&] { writeLandmarks(tmp("e.json"), l); }).find("white space"),
    std::string::npos);
  EXPECT_NE(messageOf([&] { writeLandmarks(tmp("e.mrk.json"), {}); }).find("no landmarks"),
    std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(tmp("refused_nan.csv")));
}

TEST(LandmarkIO, SyntaxErrorsGiveLineAndColumn)
{
  // JSON (nlohmann-json's byte offset as line and column; column 21 is the stray "}"), both formats
  writeBytes(tmp("pos.mrk.json"), "{\"markups\": [\n {\"controlPoints\": [}\n]}");
  std::string msg = messageOf([] { readLandmarks(tmp("pos.mrk.json")); });
  EXPECT_NE(msg.find("line 2 column 21: invalid JSON"), std::string::npos) << msg;
  writeBytes(tmp("pos.json"), "[\n {\"id\": \"A\", \"coordinates\": [1, 2, 3]}\n {\"id\": \"B\"}]");
  msg = messageOf([] { readLandmarks(tmp("pos.json")); });
  EXPECT_NE(msg.find("line 3 column 2: invalid JSON"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected Scalismo landmark JSON"), std::string::npos) << msg;
  writeBytes(tmp("trunc2.json"), "[\n {\"id\": \"A\", \"coordinates\": [1, 2");
  msg = messageOf([] { readLandmarks(tmp("trunc2.json")); });
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  // XML (expat's line and column)
  writeBytes(tmp("pos.pp"), "<PickedPoints>\n <point x=\"1\" x=\"2\" z=\"3\" name=\"A\"/>\n</PickedPoints>\n");
  msg = messageOf([] { readLandmarks(tmp("pos.pp")); });
  EXPECT_NE(msg.find("line 2 column"), std::string::npos) << msg;
  EXPECT_NE(msg.find("invalid XML: duplicate attribute"), std::string::npos) << msg;
  writeBytes(tmp("trunc2.pp"), "<PickedPoints>\n <point x=\"1\" y=\"2\" z=\"3\" name=\"A\"/>\n");
  msg = messageOf([] { readLandmarks(tmp("trunc2.pp")); });
  EXPECT_NE(msg.find("missing </PickedPoints>"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  // JSON "-0" is the integer 0 (RFC 8259, nlohmann-json); the writers write negative zero as
  // "-0.0", so it keeps its sign through a write and a read.
  writeBytes(tmp("negzero.json"), "[{\"id\": \"A\", \"coordinates\": [-0, 0, -0.0]}]");
  const auto l = readLandmarks(tmp("negzero.json"));
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0].position[0], 0.0);
  EXPECT_FALSE(std::signbit(l[0].position[1]));
  EXPECT_TRUE(std::signbit(l[0].position[2]));
  writeLandmarks(tmp("negzero2.json"), l);
  EXPECT_NE(bytes(tmp("negzero2.json")).find("-0.0"), std::string::npos);
  EXPECT_TRUE(std::signbit(readLandmarks(tmp("negzero2.json"))[0].position[2]));
}
