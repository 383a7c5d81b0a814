// Ligament definition files (LigamentDefinition): the shipped IOM definition as the Python
// reader and the published values give it, and error cases with the field in the message.
#include "LigamentDefinition.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace ligament;

namespace
{
const std::string kShipped = std::string(LIGAMENT_SOURCE_DIR) + "/Data/iom_definition.json";

std::string shippedText()
{
  std::ifstream in(kShipped);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string errorOf(const std::string& text)
{
  try
  {
    parseLigamentDefinition(text, "/some/dir/test.json");
  }
  catch (const InputError& e)
  {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to)
{
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return p == std::string::npos ? text : text.replace(p, from.size(), to);
}
} // namespace

TEST(LigamentDefinition, ShippedIomDefinition)
{
  const LigamentDefinition d = readLigamentDefinition(kShipped);
  EXPECT_EQ(d.boneA, "radius");
  EXPECT_EQ(d.boneB, "ulna");
  EXPECT_EQ(d.names(), (std::vector<std::string>{ "CB", "AB", "DOAC", "DOB", "POC" }));
  const LigamentSpec& cb = d.ligament("CB");
  EXPECT_EQ(cb.endPointMode, 0);
  EXPECT_EQ(cb.label("BoneA1"), "CBP_R");
  EXPECT_EQ(cb.label("BoneA2"), "CBD_R");
  EXPECT_EQ(cb.label("BoneB1"), "CBP_U");
  EXPECT_EQ(cb.label("BoneB2"), "CBD_U");
  EXPECT_DOUBLE_EQ(cb.thickness, 1.3); // Noda et al. 2009
  EXPECT_EQ(cb.intraBoneSamples, 10);  // the paper's 10 x 12
  EXPECT_EQ(cb.interBoneSamples, 12);
  const LigamentSpec& doac = d.ligament("DOAC");
  EXPECT_EQ(doac.endPointMode, 1);
  EXPECT_EQ(doac.label("BoneAMid"), "DOAC_R");
  EXPECT_EQ(doac.label("BoneBMid"), "DOAC_U");
  EXPECT_DOUBLE_EQ(doac.widthA, 3.2);
  EXPECT_DOUBLE_EQ(doac.widthB, 3.2);
  EXPECT_DOUBLE_EQ(d.ligament("AB").widthA, 7.0);
  EXPECT_DOUBLE_EQ(d.ligament("DOB").widthB, 4.4);
  EXPECT_THROW(cb.label("BoneAMid"), InputError);
}

TEST(LigamentDefinition, Errors)
{
  const std::string text = shippedText();
  EXPECT_NE(errorOf("{\"format_version\": 1,").find("test.json: not valid JSON"), std::string::npos);
  EXPECT_NE(errorOf(replaced(text, "\"format_version\": 1", "\"format_version\": 2"))
              .find("test.json: format_version: unsupported version 2"),
    std::string::npos);
  EXPECT_NE(errorOf(replaced(text, "\"name\": \"AB\"", "\"name\": \"CB\""))
              .find("ligaments[1].name: duplicate ligament name 'CB'"),
    std::string::npos);
  EXPECT_NE(errorOf(replaced(text, "\"end_point_mode\": \"mid_point_width\"", "\"end_point_mode\": \"x\""))
              .find("ligaments[1].end_point_mode"),
    std::string::npos);
  EXPECT_NE(errorOf(replaced(text, "\"role\": \"BoneA2\"", "\"role\": \"BoneA1\""))
              .find("ligaments[0].landmarks[1].role"),
    std::string::npos);
  EXPECT_NE(errorOf(replaced(text, "\"percent_of_length\": 64", "\"percent_of_length\": 164"))
              .find("ligaments[0].landmarks[0].percent_of_length: must be in 0..100"),
    std::string::npos);
  EXPECT_NE(errorOf(replaced(text, "\"width_mm\": 7.0", "\"width_mm\": \"7\""))
              .find("ligaments[1].width_mm: must be a number"),
    std::string::npos);
  EXPECT_NE(errorOf(replaced(text, "\"label\": \"AB_U\"", "\"label\": \"AB_R\""))
              .find("duplicate landmark label 'AB_R'"),
    std::string::npos);
  const LigamentDefinition d = parseLigamentDefinition(text, "x.json");
  try
  {
    d.ligament("XYZ");
    FAIL() << "no error for an unknown ligament";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("no ligament 'XYZ' in this definition (it has CB, AB, DOAC, DOB, POC)"),
      std::string::npos)
      << e.what();
  }
  EXPECT_THROW(readLigamentDefinition("/nonexistent/definition.json"), InputError);
  EXPECT_THROW(readLigamentDefinition(""), InputError);
}
