/**
 * @class vtkLigamentAlgorithm
 * @brief Common base of every LigamentModeling filter and reader (in the spirit of TTK's
 * ttkAlgorithm): it owns what each of them did alike.
 *
 * - RequestData: resets ErrorText and WarningText, leaves the secondary pieces empty (the
 *   filters are not data parallel: a ligament needs whole bones; piece 0 computes, see
 *   ligament::vtk::requestWholeInputs) and runs RequestLigamentData guarded: an exception
 *   (ligament::InputError, AlgorithmError, any std::exception) becomes a VTK error (shown in
 *   ParaView's Output Messages) and ErrorText, and RequestData returns 0; never a crash.
 * - RequestUpdateExtent: piece 0 asks every input for the whole data set.
 * - Progress(from, to): the progress callback of a LigamentCore call (with Abort).
 * - NumberOfThreads (0 = all) for the filters that have threads.
 * - Warn(): a VTK warning that is also collected in WarningText.
 * ErrorText / WarningText are read by clients through the information properties of the
 * same names (also from a remote pvserver: proxy.UpdatePropertyInformation()).
 * Subclasses declare their ports' data types (SetPortTypes) and compute in
 * RequestLigamentData.
 */
#pragma once

#include "LigamentModelingFiltersModule.h"

#include <vtkDataObjectAlgorithm.h>

#include <functional>
#include <string>
#include <vector>

/**
 * One property of a filter held in a member of its core options struct (`Options.mirror`):
 * Set<name> (Modified when the value changes) and Get<name>, converting between the
 * property's type and the member's (an enum member behind an int property); PrintSelf prints
 * it. The core's options struct is the one source of the defaults.
 * vtkLigamentOptionMacro(Mirror, int, Options.mirror);
 * vtkLigamentOptionClampMacro(Thickness, double, Options.thickness, 0.01, 100.0);
 * vtkLigamentOptionBooleanMacro(AllowScaling, Options.allowScaling); // also On/Off
 * vtkLigamentStringMacro(LabelArrayName, LabelArrayName); // a std::string, as const char*
 * A member of the filter itself works as well (vtkLigamentOptionMacro(Centered, bool, Centered)).
 * The wrappers (vtkParse defines __VTK_WRAP__) see the plain declarations.
 */
#ifdef __VTK_WRAP__
#define vtkLigamentOptionMacro(name, type, member)                                              \
  virtual void Set##name(type _arg);                                                            \
  virtual type Get##name()
#define vtkLigamentOptionClampMacro(name, type, member, min, max)                               \
  vtkLigamentOptionMacro(name, type, member)
#define vtkLigamentOptionBooleanMacro(name, member)                                             \
  vtkLigamentOptionMacro(name, bool, member);                                                   \
  virtual void name##On();                                                                      \
  virtual void name##Off()
#define vtkLigamentStringMacro(name, member)                                                    \
  virtual void Set##name(const char* _arg);                                                     \
  virtual const char* Get##name()
#else
/// Set<name>(settype) storing `value` (of _arg) into `member`, Get<name>() returning
/// `result`, and the PrintSelf line.
#define vtkLigamentAccessors(name, settype, gettype, member, value, result)                     \
  virtual void Set##name(settype _arg)                                                          \
  {                                                                                             \
    const auto _v = static_cast<decltype(this->member)>(value);                                 \
    if (this->member != _v)                                                                     \
    {                                                                                           \
      this->member = _v;                                                                        \
      this->Modified();                                                                         \
    }                                                                                           \
  }                                                                                             \
  virtual gettype Get##name() { return result; }                                                \
  const bool Printed##name = this->PrintedProperties.Add(#name, [this](ostream& _os) { _os << this->Get##name(); })
#define vtkLigamentOptionMacro(name, type, member)                                              \
  vtkLigamentAccessors(name, type, type, member, _arg, static_cast<type>(this->member))
#define vtkLigamentOptionClampMacro(name, type, member, min, max)                               \
  vtkLigamentAccessors(name, type, type, member,                                                \
    (_arg < (min) ? (min) : (_arg > (max) ? (max) : _arg)), static_cast<type>(this->member))
#define vtkLigamentOptionBooleanMacro(name, member)                                             \
  vtkLigamentOptionMacro(name, bool, member);                                                   \
  virtual void name##On() { this->Set##name(true); }                                            \
  virtual void name##Off() { this->Set##name(false); }
#define vtkLigamentStringMacro(name, member)                                                    \
  vtkLigamentAccessors(name, const char*, const char*, member, std::string(_arg ? _arg : ""),  \
    this->member.c_str())
/// The properties a filter prints in PrintSelf, registered by the vtkLigament*Macro
/// (vtkLigamentAlgorithm and vtkLigamentWriter print them after their own).
struct LIGAMENTMODELINGFILTERS_EXPORT vtkLigamentPrintedProperties
{
  bool Add(const char* name, std::function<void(ostream&)> print)
  {
    this->Entries.emplace_back(name, std::move(print));
    return true;
  }
  void Print(ostream& os, vtkIndent indent) const; ///< one line each: "Name: value"
  std::vector<std::pair<const char*, std::function<void(ostream&)>>> Entries;
};
#endif

class LIGAMENTMODELINGFILTERS_EXPORT vtkLigamentAlgorithm : public vtkDataObjectAlgorithm
{
public:
  vtkTypeMacro(vtkLigamentAlgorithm, vtkDataObjectAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The message of the last failed run, "" after a success.
  vtkGetCharFromStdStringMacro(ErrorText);
  /// The warnings of the last run, one a line, "" if none.
  vtkGetCharFromStdStringMacro(WarningText);

  /// Threads of the filters that have threads; 0 = all. Default 0.
  vtkSetClampMacro(NumberOfThreads, int, 0, 256);
  vtkGetMacro(NumberOfThreads, int);

  /// A VTK warning on this filter, also appended to WarningText (public for the inner
  /// pipelines of vtkIOMLigaments).
  void Warn(const std::string& message);

protected:
  vtkLigamentAlgorithm();
  ~vtkLigamentAlgorithm() override;

  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) final;
  /// The computation, on piece 0 only (unless ComputesEveryPiece); throw
  /// ligament::InputError naming the input and what to do on bad input.
  virtual int RequestLigamentData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) = 0;
  /// True when RequestLigamentData must also run on the pieces other than 0 (a filter whose
  /// ranks cooperate). Default false.
  virtual bool ComputesEveryPiece(vtkInformationVector* outputVector);
  /// Declares the ports: the data type of each input ("vtkPolyData"; with a trailing '?'
  /// optional, "vtkPointSet?") and of each output; sets their numbers.
  /// FillInputPortInformation / FillOutputPortInformation answer from them.
  void SetPortTypes(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  /// A LigamentCore progress callback mapped into [from, to] of this filter's progress; it
  /// ends the run (AlgorithmError) when ParaView's Abort was pressed
  /// (ligament::vtk::progressOf).
  std::function<void(double)> Progress(double from, double to);
  /// Whole inputs for piece 0 (ligament::vtk::requestWholeInputs).
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int NumberOfThreads = 0;
#ifndef __VTK_WRAP__
  vtkLigamentPrintedProperties PrintedProperties;
#endif
  std::vector<std::string> InputTypes;
  std::vector<std::string> OutputTypes;
  std::string ErrorText;
  std::string WarningText;

private:
  vtkLigamentAlgorithm(const vtkLigamentAlgorithm&) = delete;
  void operator=(const vtkLigamentAlgorithm&) = delete;
};
