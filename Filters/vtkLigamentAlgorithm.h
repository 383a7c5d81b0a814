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

#include <string>
#include <vector>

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
  /// Whole inputs for piece 0 (ligament::vtk::requestWholeInputs).
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int NumberOfThreads = 0;
  std::vector<std::string> InputTypes;
  std::vector<std::string> OutputTypes;
  std::string ErrorText;
  std::string WarningText;

private:
  vtkLigamentAlgorithm(const vtkLigamentAlgorithm&) = delete;
  void operator=(const vtkLigamentAlgorithm&) = delete;
};
