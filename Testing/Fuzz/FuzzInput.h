// What the fuzz targets share: the fuzzer's bytes as a file (the readers
// take file names), and VTK kept quiet (errors are expected results here).

#ifndef FuzzInput_h
#define FuzzInput_h

#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkObject.h"
#include "vtkUnstructuredGrid.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace fuzz
{
inline void Quiet()
{
  static bool once = [] {
    vtkObject::GlobalWarningDisplayOff();
    return true;
  }();
  (void)once;
}

/** Writes bytes to a per-process file with the given suffix; its path. */
inline std::string WriteFile(const uint8_t* data, size_t size, const std::string& suffix)
{
  const std::string path = "/tmp/tetflow-fuzz-" + std::to_string(getpid()) + suffix;
  if (FILE* f = std::fopen(path.c_str(), "wb"))
  {
    if (size)
    {
      std::fwrite(data, 1, size, f);
    }
    std::fclose(f);
  }
  return path;
}

/** A mesh a reader accepted must not point outside its points. */
inline void CheckConnectivity(vtkUnstructuredGrid* out)
{
  if (out && out->GetNumberOfCells() > 0)
  {
    double range[2];
    out->GetCells()->GetConnectivityArray()->GetRange(range);
    if (range[0] < 0 || range[1] >= out->GetNumberOfPoints())
    {
      std::abort();  // accepted a file with connectivity out of range
    }
  }
}
}

#endif
