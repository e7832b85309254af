// libFuzzer target: vtkTetGenMeshReader on arbitrary bytes, split at the
// first NUL into BASE.node and BASE.ele.  It must never crash; a mesh it
// accepts has in-range connectivity.
#include "FuzzInput.h"
#include "vtkCellArray.h"
#include "vtkNew.h"
#include "vtkTetGenMeshReader.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  fuzz::Quiet();
  const uint8_t* split = std::find(data, data + size, uint8_t(0));
  const size_t nodeSize = static_cast<size_t>(split - data);
  const std::string node = fuzz::WriteFile(data, nodeSize, ".node");
  fuzz::WriteFile(split == data + size ? split : split + 1,
    split == data + size ? 0 : size - nodeSize - 1, ".ele");
  vtkNew<vtkTetGenMeshReader> reader;
  reader->SetFileName(node.c_str());
  reader->Update();
  fuzz::CheckConnectivity(reader->GetOutput());
  return 0;
}
