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
  fuzz::CheckConnectivity(reader->GetOutput());
  return 0;
}
