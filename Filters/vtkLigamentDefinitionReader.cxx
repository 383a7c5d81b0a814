#include "vtkLigamentDefinitionReader.h"

#include "LigamentDefinitionDetails.h"
#include "MeshConversion.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <fstream>
#include <functional>
#include <iterator>
#include <limits>

vtkStandardNewMacro(vtkLigamentDefinitionReader);

vtkLigamentDefinitionReader::vtkLigamentDefinitionReader()
{
  this->SetPortTypes({}, { "vtkTable" });
}

vtkLigamentDefinitionReader::~vtkLigamentDefinitionReader() = default;

int vtkLigamentDefinitionReader::CanReadFile(const char* fileName)
{
  std::ifstream in(fileName ? fileName : "", std::ios::binary);
  std::string head(4096, '\0');
  in.read(&head[0], static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find("\"LigamentModeling ligament definition\"") != std::string::npos ? 1 : 0;
}

namespace
{
using Spec = ligament::LigamentSpec;
using Details = ligament::LigamentSpecDetails;
/// A column of the table: its name, type and value for one ligament.
template <class Value>
using Column = std::pair<std::string, std::function<Value(const Spec&, const Details&)>>;

void addStrings(vtkFieldData* fd, const char* name, const std::vector<std::string>& values)
{
  vtkNew<vtkStringArray> a;
  a->SetName(name);
  for (const auto& v : values)
    a->InsertNextValue(v);
  fd->AddArray(a);
}

/// Adds one column per entry of `columns`, of array type Array, a value per ligament.
template <class Array, class Value>
void addColumns(vtkTable* table, const ligament::LigamentDefinitionDetails& d,
  const std::vector<Column<Value>>& columns)
{
  for (const auto& [name, value] : columns)
  {
    vtkNew<Array> a;
    a->SetName(name.c_str());
    for (std::size_t i = 0; i < d.ligaments.size(); ++i)
      a->InsertNextValue(value(d.definition.ligaments[i], d.ligaments[i]));
    table->AddColumn(a);
  }
}

const ligament::LandmarkSpecDetails* landmarkOf(const Details& x, const std::string& role)
{
  for (const auto& l : x.landmarks)
    if (l.role == role)
      return &l;
  return nullptr;
}

const char* const kRoles[] = { "BoneA1", "BoneA2", "BoneB1", "BoneB2", "BoneAMid", "BoneBMid" };
} // namespace

int vtkLigamentDefinitionReader::RequestLigamentData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  using namespace ligament;
  vtkTable* output = vtkTable::GetData(outputVector, 0);
  const LigamentDefinitionDetails d =
    readLigamentDefinitionDetails(this->FileName ? this->FileName : "");
  const std::string boneA = d.definition.boneA, boneB = d.definition.boneB;
  std::vector<Column<std::string>> text = {
    { "Name", [](const Spec& s, const Details&) { return s.name; } },
    { "FullName", [](const Spec& s, const Details&) { return s.fullName; } },
    { "Mode", [](const Spec&, const Details& x) { return x.mode; } },
    { "BoneA", [&](const Spec&, const Details&) { return boneA; } },
    { "BoneB", [&](const Spec&, const Details&) { return boneB; } },
    { "LandmarkRoles", [](const Spec&, const Details& x) {
       std::string order;
       for (const auto& l : x.landmarks)
         order += (order.empty() ? "" : ",") + l.role;
       return order;
     } },
  };
  std::vector<Column<double>> numbers;
  for (const std::string role : kRoles)
  {
    text.push_back({ role, [role](const Spec&, const Details& x) {
      const auto* l = landmarkOf(x, role);
      return l ? l->label : std::string();
    } });
    text.push_back({ role + "Source", [role](const Spec&, const Details& x) {
      const auto* l = landmarkOf(x, role);
      return l ? l->source : std::string();
    } });
    text.push_back({ role + "Note", [role](const Spec&, const Details& x) {
      const auto* l = landmarkOf(x, role);
      return l ? l->note : std::string();
    } });
    numbers.push_back({ role + "Percent", [role](const Spec&, const Details& x) {
      const auto* l = landmarkOf(x, role);
      return l ? l->percentOfLength : std::numeric_limits<double>::quiet_NaN();
    } });
  }
  for (const auto& [name, member] :
    std::vector<std::pair<std::string, std::string Details::*>>{ { "WidthSource", &Details::widthSource },
      { "ThicknessSource", &Details::thicknessSource }, { "SamplesSource", &Details::samplesSource },
      { "WidthNote", &Details::widthNote }, { "ThicknessNote", &Details::thicknessNote },
      { "SamplesNote", &Details::samplesNote } })
  {
    text.push_back({ name, [m = member](const Spec&, const Details& x) { return x.*m; } });
  }
  numbers.push_back({ "WidthA", [](const Spec& s, const Details&) { return s.widthA; } });
  numbers.push_back({ "WidthB", [](const Spec& s, const Details&) { return s.widthB; } });
  numbers.push_back({ "Thickness", [](const Spec& s, const Details&) { return s.thickness; } });
  const std::vector<Column<int>> integers = {
    { "EndPointMode", [](const Spec& s, const Details&) { return s.endPointMode; } },
    { "IntraBoneSamples", [](const Spec& s, const Details&) { return s.intraBoneSamples; } },
    { "InterBoneSamples", [](const Spec& s, const Details&) { return s.interBoneSamples; } },
  };
  addColumns<vtkStringArray>(output, d, text);
  addColumns<vtkDoubleArray>(output, d, numbers);
  addColumns<vtkIntArray>(output, d, integers);

  vtkFieldData* fd = output->GetFieldData();
  ligament::vtk::addField(fd, "DefinitionName", d.definition.name);
  ligament::vtk::addField(fd, "DefinitionPath", d.definition.path);
  ligament::vtk::addField(fd, "FormatVersion", static_cast<double>(d.formatVersion));
  ligament::vtk::addField(fd, "Units", d.units);
  ligament::vtk::addField(fd, "PercentOfLength", d.percentOfLength);
  ligament::vtk::addField(fd, "BoneAName", d.definition.boneA);
  ligament::vtk::addField(fd, "BoneBName", d.definition.boneB);
  ligament::vtk::addField(fd, "BoneASuffix", d.boneASuffix);
  ligament::vtk::addField(fd, "BoneBSuffix", d.boneBSuffix);
  ligament::vtk::addField(fd, "DefaultIntraBoneSamples", static_cast<double>(d.defaultIntraBoneSamples));
  ligament::vtk::addField(fd, "DefaultInterBoneSamples", static_cast<double>(d.defaultInterBoneSamples));
  ligament::vtk::addField(fd, "DefaultThickness", d.defaultThickness);
  std::vector<std::string> keys, citations, dois;
  for (const auto& src : d.sources)
  {
    keys.push_back(src.key);
    citations.push_back(src.citation);
    dois.push_back(src.doi);
  }
  addStrings(fd, "SourceKeys", keys);
  addStrings(fd, "SourceCitations", citations);
  addStrings(fd, "SourceDOIs", dois);
  return 1;
}
