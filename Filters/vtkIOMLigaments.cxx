#include "vtkIOMLigaments.h"

#include "LigamentDefinition.h"
#include "MeshConversion.h"
#include "vtkExtrudeLigament.h"
#include "vtkLigamentSheet.h"
#include "vtkPlaceLandmarksByPercentage.h"
#include "vtkTetrahedralizeLigament.h"
#include "vtkTransferLandmarks.h"

#include <vtkAppendPolyData.h>
#include <vtkCommand.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkDataArraySelection.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkExecutive.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkObjectFactory.h>
#include <vtkPointSet.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtksys/SystemTools.hxx>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <cctype>
#include <dlfcn.h>
#include <map>

vtkStandardNewMacro(vtkIOMLigaments);

namespace
{
const std::string kWhat = "IOMLigaments";

/// Watches an inner filter of the one-step pipeline: maps its progress into [from, to] of
/// the outer filter, passes the outer Abort on, and keeps its error and warning messages
/// (an observed ErrorEvent is not printed) so that the outer filter reports them once.
class InnerWatcher : public vtkCommand
{
public:
  static InnerWatcher* New() { return new InnerWatcher; }
  vtkAlgorithm* Outer = nullptr;
  double From = 0, To = 1;
  std::string Error;
  std::vector<std::string> Warnings;

  void Execute(vtkObject* caller, unsigned long event, void* data) override
  {
    auto* inner = vtkAlgorithm::SafeDownCast(caller);
    if (event == vtkCommand::ProgressEvent && inner)
    {
      this->Outer->UpdateProgress(this->From + (this->To - this->From) * inner->GetProgress());
      if (this->Outer->GetAbortExecute())
        inner->SetAbortExecute(1);
    }
    else if (event == vtkCommand::ErrorEvent)
    {
      // The first error is the filter's own; its executive then reports the failed request.
      if (this->Error.empty())
        this->Error = strip(data ? static_cast<const char*>(data) : "");
    }
    else if (event == vtkCommand::WarningEvent)
    {
      this->Warnings.push_back(strip(data ? static_cast<const char*>(data) : ""));
    }
  }

  /// "ERROR: In file, line N\nvtkClass (0x..): message\n\n" -> "message".
  static std::string strip(std::string m)
  {
    const auto p = m.find("): ");
    if (p != std::string::npos)
      m = m.substr(p + 3);
    while (!m.empty() && std::isspace(static_cast<unsigned char>(m.back())))
      m.pop_back();
    return m;
  }
};

/// Ends the run when it was aborted (the flag is cleared: the next run starts afresh).
void throwIfAborted(vtkAlgorithm* self, const std::string& where)
{
  if (self->GetAbortExecute())
  {
    self->SetAbortExecute(0);
    throw ligament::AlgorithmError(kWhat + ": aborted by the user " + where);
  }
}

/// Updates `last` (the end of an inner pipeline) and throws the first error of any of
/// `filters` as an InputError prefixed with `context`; warnings go to the outer filter.
std::vector<std::string> run(vtkIOMLigaments* self, vtkAlgorithm* last,
  const std::vector<vtkAlgorithm*>& filters, double from, double to, const std::string& context)
{
  vtkNew<InnerWatcher> w;
  w->Outer = self;
  const double step = (to - from) / static_cast<double>(filters.size());
  std::vector<std::pair<vtkAlgorithm*, unsigned long>> tags;
  std::vector<std::pair<vtkExecutive*, unsigned long>> execs;
  for (std::size_t i = 0; i < filters.size(); ++i)
  {
    // One watcher per filter for the progress range, all sharing the messages.
    vtkNew<InnerWatcher> range;
    range->Outer = self;
    range->From = from + step * static_cast<double>(i);
    range->To = from + step * static_cast<double>(i + 1);
    tags.emplace_back(filters[i], filters[i]->AddObserver(vtkCommand::ProgressEvent, range));
    tags.emplace_back(filters[i], filters[i]->AddObserver(vtkCommand::ErrorEvent, w));
    tags.emplace_back(filters[i], filters[i]->AddObserver(vtkCommand::WarningEvent, w));
    execs.emplace_back(filters[i]->GetExecutive(),
      filters[i]->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, w));
  }
  last->Update();
  for (const auto& [f, tag] : tags)
    f->RemoveObserver(tag);
  for (const auto& [e, tag] : execs)
    e->RemoveObserver(tag);
  for (const auto& m : w->Warnings)
    self->Warn(kWhat + ": " + context + ": " + m);
  throwIfAborted(self, "(" + context + ")");
  if (!w->Error.empty())
    throw ligament::InputError(kWhat + ": " + context + ": " + w->Error);
  return w->Warnings;
}

/// The first value of a numeric field-data array, NaN when absent.
double numericField(vtkDataObject* data, const std::string& name)
{
  vtkFieldData* fd = data ? data->GetFieldData() : nullptr;
  vtkDataArray* a = fd ? fd->GetArray(name.c_str()) : nullptr;
  if (!a || a->GetNumberOfTuples() == 0)
    return std::numeric_limits<double>::quiet_NaN();
  return a->GetComponent(0, 0);
}

// The Summary table's numeric columns from each step's field data (after Seconds,
// SheetPoints, SheetCells and RadiusEdgeBound).
const std::vector<std::string> kSheetFields = { "WidthA", "WidthB", "Length",
  "IntraBoneSamples", "MaxContactShift" };
const std::vector<std::string> kSolidFields = { "SheetArea", "Volume", "MeasuredThickness",
  "MinThickness", "MaxThickness" };
const std::vector<std::string> kTetFields = { "NumberOfTetrahedra", "MinRadiusEdgeRatio",
  "MaxRadiusEdgeRatio", "ShareAboveRadiusEdgeBound", "TetrahedraAboveRadiusEdgeBound",
  "MinDihedralAngle", "MaxDihedralAngle", "InvertedTetrahedra", "SurfaceRemeshed",
  "RemeshEdgeLength", "FirstPassShareAboveBound", "FiberLength" };


template <class T>
vtkSmartPointer<T> copyOf(T* in)
{
  auto out = vtkSmartPointer<T>::Take(in->NewInstance());
  out->ShallowCopy(in);
  return out;
}
} // namespace

vtkIOMLigaments::vtkIOMLigaments()
{
  // Outputs: the ligaments, the landmarks, the radius and the ulna with every ligament's
  // contact vertices, the sheets, the solids, the summary.
  this->SetPortTypes(
    { "vtkPolyData", "vtkPolyData", "vtkPointSet?", "vtkPolyData?", "vtkPolyData?" },
    { "vtkMultiBlockDataSet", "vtkPolyData", "vtkPolyData", "vtkPolyData",
      "vtkMultiBlockDataSet", "vtkMultiBlockDataSet", "vtkTable" });
  this->UpdateLigamentInfo();
}

vtkIOMLigaments::~vtkIOMLigaments() = default;

void vtkIOMLigaments::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "DefinitionFile: " << this->GetResolvedDefinitionFile() << "\n"
     << indent << "Tetrahedralize: " << this->Tetrahedralize << "\n"
     << indent << "MaxRadiusEdgeRatio: " << this->MaxRadiusEdgeRatio << "\n"
     << indent << "Mirror: " << this->Mirror << "\n"
     << indent << "LandmarksOntoCrest: " << this->LandmarksOntoCrest << "\n"
     << indent << "ContinueOnFailure: " << this->ContinueOnFailure << "\n";
}

const std::vector<std::string>& vtkIOMLigaments::SummaryColumns()
{
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = { "Seconds", "SheetPoints", "SheetCells", "RadiusEdgeBound" };
    for (const auto* list : { &kSheetFields, &kSolidFields, &kTetFields })
      c.insert(c.end(), list->begin(), list->end());
    return c;
  }();
  return columns;
}

std::string vtkIOMLigaments::DefaultDefinitionFile()
{
  std::vector<std::string> candidates;
  // Installed: <prefix>/lib/paraview-5.11/plugins/LigamentModeling/LigamentModeling.so and
  // <prefix>/share/LigamentModeling/iom_definition.json.
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&vtkIOMLigaments::DefaultDefinitionFile), &info) &&
    info.dli_fname)
  {
    const std::string dir = vtksys::SystemTools::GetFilenamePath(
      vtksys::SystemTools::CollapseFullPath(info.dli_fname));
    candidates.push_back(dir + "/../../../../share/LigamentModeling/iom_definition.json");
    candidates.push_back(dir + "/../../../share/LigamentModeling/iom_definition.json");
  }
#ifdef LIGAMENT_SOURCE_DATA_DIR
  candidates.push_back(std::string(LIGAMENT_SOURCE_DATA_DIR) + "/iom_definition.json");
#endif
  for (const auto& c : candidates)
  {
    if (vtksys::SystemTools::FileExists(c, true))
      return vtksys::SystemTools::CollapseFullPath(c);
  }
  return std::string();
}

std::string vtkIOMLigaments::GetResolvedDefinitionFile() const
{
  return this->DefinitionFile.empty() ? DefaultDefinitionFile() : this->DefinitionFile;
}

void vtkIOMLigaments::SetDefinitionFile(const char* path)
{
  const std::string p = path ? path : "";
  if (p == this->DefinitionFile)
    return;
  this->DefinitionFile = p;
  this->UpdateLigamentInfo();
  this->Modified();
}

vtkDataArraySelection* vtkIOMLigaments::GetLigamentInfo()
{
  this->UpdateLigamentInfo();
  return this->LigamentInfo;
}

void vtkIOMLigaments::ClearLigamentStatus()
{
  this->LigamentSelection->RemoveAllArrays();
  this->ExplicitSelection = true;
  this->Modified();
}

void vtkIOMLigaments::SetLigamentStatus(const char* name, int status)
{
  if (!name)
    return;
  this->LigamentSelection->AddArray(name, status != 0);
  this->LigamentSelection->SetArraySetting(name, status != 0);
  this->ExplicitSelection = true;
  this->Modified();
}

bool vtkIOMLigaments::IsLigamentChosen(const std::string& name) const
{
  if (!this->ExplicitSelection)
    return true;
  return this->LigamentSelection->ArrayExists(name.c_str()) &&
    this->LigamentSelection->ArrayIsEnabled(name.c_str());
}

void vtkIOMLigaments::UpdateLigamentInfo()
{
  // The names of the current definition with the current choice. A definition that cannot
  // be read leaves the list empty; RequestData reports why.
  std::vector<std::string> names;
  try
  {
    names = ligament::readLigamentDefinition(this->GetResolvedDefinitionFile()).names();
  }
  catch (const std::exception&)
  {
  }
  this->LigamentInfo->RemoveAllArrays();
  for (const auto& n : names)
    this->LigamentInfo->AddArray(n.c_str(), this->IsLigamentChosen(n));
}

vtkMTimeType vtkIOMLigaments::GetMTime()
{
  return std::max(this->Superclass::GetMTime(), this->LigamentSelection->GetMTime());
}

int vtkIOMLigaments::RequestLigamentData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  using ligament::InputError;
  auto* output = vtkMultiBlockDataSet::GetData(outputVector, 0);
  auto* landmarksOut = vtkPolyData::GetData(outputVector, 1);
  // No ligament's progress text before or after the run, however it ends (an observer of the
  // next run must not see the last ligament of this one).
  struct ClearText
  {
    vtkAlgorithm* Self;
    ~ClearText() { this->Self->SetProgressText(nullptr); }
  } clearText{ this };
  this->SetProgressText(nullptr);
  this->UpdateProgress(0.0);

  const std::string file = this->GetResolvedDefinitionFile();
  if (file.empty())
  {
    throw InputError(kWhat + ": the shipped ligament definition (Data/iom_definition.json) "
                             "was not found; set Definition File to a definition (.json)");
  }
  const ligament::LigamentDefinition def = ligament::readLigamentDefinition(file);
  // The chosen ligaments in the definition's order; a chosen name that the definition
  // does not have (an old state file, a typo in a script) is refused.
  for (int i = 0; i < this->LigamentSelection->GetNumberOfArrays(); ++i)
  {
    if (this->ExplicitSelection && this->LigamentSelection->GetArraySetting(i))
      def.ligament(this->LigamentSelection->GetArrayName(i));
  }
  std::vector<const ligament::LigamentSpec*> chosen;
  for (const auto& n : def.names())
  {
    if (this->IsLigamentChosen(n))
      chosen.push_back(&def.ligament(n));
  }
  if (chosen.empty())
  {
    throw InputError(kWhat + ": no ligament selected; tick at least one of the definition's "
                             "ligaments (Ligaments)");
  }

  auto bone = [&](int port, const char* name) {
    vtkPolyData* in = vtkPolyData::GetData(inputVector[port], 0);
    if (!in || in->GetNumberOfPoints() == 0)
      throw InputError(kWhat + ": input " + name + " is missing or empty; connect the " +
        name + " surface (mm)");
    return copyOf(in);
  };
  auto radius = bone(0, "Radius");
  auto ulna = bone(1, "Ulna");
  auto optional = [&](int port) -> vtkDataObject* {
    return inputVector[port]->GetNumberOfInformationObjects() > 0
      ? inputVector[port]->GetInformationObject(0)->Get(vtkDataObject::DATA_OBJECT())
      : nullptr;
  };
  auto* givenLandmarks = vtkPointSet::SafeDownCast(optional(2));
  auto* radiusModel = vtkPolyData::SafeDownCast(optional(3));
  auto* ulnaModel = vtkPolyData::SafeDownCast(optional(4));

  // Landmarks: given, or transferred from the atlas (the first 30 % of the progress).
  vtkSmartPointer<vtkPointSet> landmarks;
  double start = 0.02;
  if (givenLandmarks)
  {
    if (radiusModel || ulnaModel)
      this->Warn(kWhat + ": Landmarks is connected, so RadiusModel and UlnaModel are not used "
                         "(disconnect Landmarks to transfer the atlas landmarks)");
    landmarks = copyOf(givenLandmarks);
  }
  else if (radiusModel && ulnaModel)
  {
    vtkNew<vtkAppendPolyData> both;
    std::vector<vtkSmartPointer<vtkTransferLandmarks>> transfers;
    const std::pair<vtkPolyData*, vtkPolyData*> pairs[2] = { { radiusModel, radius },
      { ulnaModel, ulna } };
    const char* names[2] = { "radius", "ulna" };
    for (int b = 0; b < 2; ++b)
    {
      auto t = vtkSmartPointer<vtkTransferLandmarks>::New();
      t->SetInputData(0, copyOf(pairs[b].first));
      t->SetInputData(1, pairs[b].second);
      t->SetMirror(this->Mirror);
      run(this, t, { t }, 0.02 + 0.12 * b, 0.14 + 0.12 * b,
        std::string("landmark transfer to the ") + names[b]);
      transfers.push_back(t);
    }
    for (int b = 0; b < 2; ++b)
    {
      auto transferred = copyOf(vtkPolyData::SafeDownCast(transfers[b]->GetOutputDataObject(0)));
      if (!this->LandmarksOntoCrest)
      {
        both->AddInputData(transferred);
        continue;
      }
      // Each landmark onto the crest facing the other bone at its transferred height.
      vtkNew<vtkPlaceLandmarksByPercentage> crest;
      crest->SetInputData(0, pairs[b].second);
      crest->SetInputData(1, pairs[1 - b].second);
      crest->SetInputData(2, transferred);
      run(this, crest, { crest }, 0.26 + 0.02 * b, 0.28 + 0.02 * b,
        std::string("transferred landmarks onto the crest of the ") + names[b]);
      both->AddInputData(copyOf(vtkPolyData::SafeDownCast(crest->GetOutputDataObject(0))));
    }
    both->Update();
    landmarks = copyOf(both->GetOutput());
    start = 0.3;
  }
  else
  {
    throw InputError(kWhat + ": no landmarks: connect either Landmarks (labelled points with "
                             "a string point array Label) or both RadiusModel and UlnaModel "
                             "(shape models with landmarks, e.g. from the Shape Model Reader)");
  }
  landmarksOut->ShallowCopy(landmarks);

  auto* sheetsOut = vtkMultiBlockDataSet::GetData(outputVector, 4);
  auto* solidsOut = vtkMultiBlockDataSet::GetData(outputVector, 5);
  auto* summary = vtkTable::GetData(outputVector, 6);
  const auto n = static_cast<unsigned int>(chosen.size());
  for (auto* mb : { output, sheetsOut, solidsOut })
    mb->SetNumberOfBlocks(n);
  vtkNew<vtkStringArray> colName, colStatus, colError, colWarnings;
  colName->SetName("Name");
  colStatus->SetName("Status");
  colError->SetName("Error");
  colWarnings->SetName("Warnings");
  std::map<std::string, vtkSmartPointer<vtkDoubleArray>> numbers;
  for (const auto& c : SummaryColumns())
  {
    numbers[c] = vtkSmartPointer<vtkDoubleArray>::New();
    numbers[c]->SetName(c.c_str());
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double span = (1.0 - start) / static_cast<double>(chosen.size());
  for (unsigned int i = 0; i < n; ++i)
  {
    const ligament::LigamentSpec& s = *chosen[i];
    for (auto* mb : { output, sheetsOut, solidsOut })
      mb->GetMetaData(i)->Set(vtkCompositeDataSet::NAME(), s.name.c_str());
    // The stop point between ligaments: a progress observer sees the new text (the ligament
    // about to be built) with the first progress event of that ligament and may Abort.
    const double from = start + span * static_cast<double>(i);
    this->SetProgressText(("ligament " + s.name + " (" + std::to_string(i + 1) + " of " +
      std::to_string(n) + ")").c_str());
    this->UpdateProgress(from);
    throwIfAborted(this, "after " + std::to_string(i) + " of " + std::to_string(n) + " ligaments");
    const auto t0 = std::chrono::steady_clock::now();
    vtkNew<vtkLigamentSheet> sheet;
    sheet->SetInputData(0, radius);
    sheet->SetInputData(1, ulna);
    sheet->SetInputData(2, landmarks);
    sheet->SetLigamentName(s.name.c_str());
    sheet->SetEndPointMode(s.endPointMode);
    if (s.endPointMode == vtkLigamentSheet::FOUR_LANDMARKS)
    {
      sheet->SetBoneALandmark1(s.label("BoneA1").c_str());
      sheet->SetBoneALandmark2(s.label("BoneA2").c_str());
      sheet->SetBoneBLandmark1(s.label("BoneB1").c_str());
      sheet->SetBoneBLandmark2(s.label("BoneB2").c_str());
    }
    else
    {
      sheet->SetBoneAMidLandmark(s.label("BoneAMid").c_str());
      sheet->SetBoneBMidLandmark(s.label("BoneBMid").c_str());
      sheet->SetBoneAWidth(s.widthA);
      sheet->SetBoneBWidth(s.widthB);
    }
    sheet->SetComputeBoneAxes(true);
    sheet->SetIntraBoneSamples(s.intraBoneSamples);
    sheet->SetInterBoneSamples(s.interBoneSamples);
    sheet->SetContactVertices(this->ContactVertices);
    sheet->SetMaxLandmarkDistance(this->MaxLandmarkDistance);
    vtkNew<vtkExtrudeLigament> solid;
    solid->SetInputConnection(0, sheet->GetOutputPort(0));
    solid->SetInputConnection(1, sheet->GetOutputPort(1)); // the solid conforms to the bones
    solid->SetInputConnection(2, sheet->GetOutputPort(2));
    solid->SetThickness(s.thickness);
    vtkNew<vtkTetrahedralizeLigament> tets;
    tets->SetInputConnection(solid->GetOutputPort(0));
    tets->SetMaxRadiusEdgeRatio(this->MaxRadiusEdgeRatio);
    vtkAlgorithm* last = this->Tetrahedralize ? static_cast<vtkAlgorithm*>(tets.Get())
                                              : static_cast<vtkAlgorithm*>(solid.Get());
    std::vector<vtkAlgorithm*> steps = { sheet, solid };
    if (this->Tetrahedralize)
      steps.push_back(tets);
    std::vector<std::string> warnings;
    std::string error;
    try
    {
      warnings = run(this, last, steps, from, from + span, "ligament " + s.name);
    }
    catch (const ligament::InputError& e)
    {
      // Aborts are AlgorithmErrors: they always end the run.
      if (!this->ContinueOnFailure)
        throw;
      error = e.what();
      this->Warn(error + " (ContinueOnFailure: the next ligaments are still built)");
    }
    const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    colName->InsertNextValue(s.name);
    colStatus->InsertNextValue(error.empty() ? "ok" : "failed");
    colError->InsertNextValue(error);
    std::string joined;
    for (const auto& w : warnings)
      joined += (joined.empty() ? "" : "\n") + w;
    colWarnings->InsertNextValue(joined);
    numbers["Seconds"]->InsertNextValue(seconds);
    if (!error.empty())
    {
      // Empty blocks; the next ligament takes the bones as refined before this one.
      for (auto* mb : { output, sheetsOut, solidsOut })
        mb->SetBlock(i, nullptr);
      for (const auto& c : SummaryColumns())
      {
        if (c != "Seconds")
          numbers[c]->InsertNextValue(nan);
      }
      continue;
    }
    auto* sheetData = vtkPolyData::SafeDownCast(sheet->GetOutputDataObject(0));
    auto* solidData = solid->GetOutputDataObject(0);
    vtkDataObject* tetData = this->Tetrahedralize ? tets->GetOutputDataObject(0) : nullptr;
    numbers["SheetPoints"]->InsertNextValue(static_cast<double>(sheetData->GetNumberOfPoints()));
    numbers["SheetCells"]->InsertNextValue(static_cast<double>(sheetData->GetNumberOfCells()));
    numbers["RadiusEdgeBound"]->InsertNextValue(this->Tetrahedralize ? this->MaxRadiusEdgeRatio : nan);
    for (const auto& f : kSheetFields)
      numbers[f]->InsertNextValue(numericField(sheetData, f));
    for (const auto& f : kSolidFields)
      numbers[f]->InsertNextValue(numericField(solidData, f));
    for (const auto& f : kTetFields)
      numbers[f]->InsertNextValue(numericField(tetData, f));
    output->SetBlock(i, copyOf(vtkDataObject::SafeDownCast(last->GetOutputDataObject(0))));
    sheetsOut->SetBlock(i, copyOf(vtkDataObject::SafeDownCast(sheetData)));
    solidsOut->SetBlock(i, copyOf(solidData));
    // The next ligament inserts its contact points into the bones refined so far (their
    // vertex ids stay valid: refinement only appends vertices).
    radius = copyOf(vtkPolyData::SafeDownCast(solid->GetOutputDataObject(1)));
    ulna = copyOf(vtkPolyData::SafeDownCast(solid->GetOutputDataObject(2)));
  }
  summary->AddColumn(colName);
  summary->AddColumn(colStatus);
  summary->AddColumn(colError);
  summary->AddColumn(colWarnings);
  for (const auto& c : SummaryColumns())
    summary->AddColumn(numbers[c]);
  vtkPolyData::GetData(outputVector, 2)->ShallowCopy(radius);
  vtkPolyData::GetData(outputVector, 3)->ShallowCopy(ulna);
  ligament::vtk::addField(output->GetFieldData(), "DefinitionFile", file);
  this->UpdateProgress(1.0);
  return 1;
}
