// What the fuzz targets share: the fuzzer's bytes as a file (the readers
// take file names), and VTK kept quiet (errors are expected results here).

#ifndef FuzzInput_h
#define FuzzInput_h

#include "vtkObject.h"

#include <cstdint>
#include <cstdio>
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
}

#endif
