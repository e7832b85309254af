// The memory a request may take before it is refused: a step that would
// need more than this (a huge image, TetGen asked for billions of cells)
// gets a clear error instead of failing, or crashing, part way.

#ifndef tetflowAvailableMemory_h
#define tetflowAvailableMemory_h

#include <fstream>
#include <string>

namespace tetflow
{

/** Bytes of memory available now (MemAvailable of /proc/meminfo: free
 *  memory and the page cache that can be dropped), 0 if unknown. */
inline double AvailableMemory()
{
  std::ifstream meminfo("/proc/meminfo");
  std::string key, unit;
  double kb = 0.0;
  while (meminfo >> key >> kb >> unit)
  {
    if (key == "MemAvailable:")
    {
      return 1024.0 * kb;
    }
  }
  return 0.0;
}

}

#endif
