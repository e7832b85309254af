/**
 * @class   vtkMultiPartEXRReader
 * @brief   Reads the parts of a multi-part OpenEXR file (as written by
 *          vtkMultiPartEXRWriter) into images with an "RGBA" float array.
 *
 * ReadInformation() lists the parts (names, comments, size); GetPart(i)
 * reads part i's R, G, B, A channels (missing channels read as 0, A as 1)
 * into a vtkImageData, bottom row first as VTK orders images.
 */

#ifndef vtkMultiPartEXRReader_h
#define vtkMultiPartEXRReader_h

#include "tetflowSimulatorModule.h"
#include "vtkObject.h"

#include <string>
#include <vector>

class vtkImageData;

class TETFLOWSIMULATOR_EXPORT vtkMultiPartEXRReader : public vtkObject
{
public:
  static vtkMultiPartEXRReader* New();
  vtkTypeMacro(vtkMultiPartEXRReader, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);

  /** Reads the part list; false (with an error) if the file is not OpenEXR. */
  bool ReadInformation();
  int GetNumberOfParts() { return static_cast<int>(this->Names.size()); }
  const char* GetPartName(int i);
  const char* GetPartComment(int i);
  /** True if part i's channels are stored as half floats (11 bits of
   *  mantissa: values within ~5e-4 of the floats written). */
  bool GetPartHalfFloat(int i);

  /** Reads part i into image; false on failure. */
  bool GetPart(int i, vtkImageData* image);

protected:
  vtkMultiPartEXRReader() = default;
  ~vtkMultiPartEXRReader() override = default;

  std::string FileName;
  std::vector<std::string> Names, Comments;
  std::vector<bool> HalfFloat;

private:
  vtkMultiPartEXRReader(const vtkMultiPartEXRReader&) = delete;
  void operator=(const vtkMultiPartEXRReader&) = delete;
};

#endif
