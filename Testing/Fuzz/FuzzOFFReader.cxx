// libFuzzer target: vtkOFFTetrahedraReader on arbitrary bytes.  It must
// never crash; a file it accepts has in-range connectivity.
#include "FuzzInput.h"
#include "vtkCellArray.h"
#include "vtkNew.h"
#include "vtkOFFTetrahedraReader.h"
#include "vtkUnstructuredGrid.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  fuzz::Quiet();
  const std::string path = fuzz::WriteFile(data, size, ".off");
  vtkNew<vtkOFFTetrahedraReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid* out = reader->GetOutput();
  if (out && out->GetNumberOfCells() > 0)
  {
    double range[2];
    out->GetCells()->GetConnectivityArray()->GetRange(range);
    if (range[0] < 0 || range[1] >= out->GetNumberOfPoints())
    {
      std::abort();  // accepted a file with connectivity out of range
    }
  }
  return 0;
}
