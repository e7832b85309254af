/**
 * @class   vtkMultiPartEXRWriter
 * @brief   Writes renderer-board layers and their composite as one
 *          multi-part OpenEXR file (OpenEXR's C++ library).
 *
 * Each part is a scanline image named after its layer ("board 0", ...,
 * "composite") with float (or half) channels R, G, B, A, premultiplied by
 * alpha as OpenEXR expects.  Parts are images with a 4-component float
 * point array (vtkCompositionNetworkImageFilter's "RGBA"), all the same
 * size.  The file is written to a temporary name next to FileName,
 * flushed to disk and renamed, so a failed write leaves nothing behind and
 * a crash after the rename no partial file.
 */

#ifndef vtkMultiPartEXRWriter_h
#define vtkMultiPartEXRWriter_h

#include "tetflowSimulatorModule.h"
#include "vtkObject.h"

#include <string>
#include <vector>

class vtkImageData;

class TETFLOWSIMULATOR_EXPORT vtkMultiPartEXRWriter : public vtkObject
{
public:
  static vtkMultiPartEXRWriter* New();
  vtkTypeMacro(vtkMultiPartEXRWriter, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);

  ///@{
  /** Half-float channels instead of float (default off). */
  vtkSetMacro(HalfFloat, bool);
  vtkGetMacro(HalfFloat, bool);
  ///@}

  /** Adds a part (the image is referenced until Write()); comment, if
   *  given, is stored as the part's "comments" string attribute. */
  void AddPart(const char* name, vtkImageData* image, const char* comment = nullptr);
  void RemoveAllParts();
  int GetNumberOfParts() { return static_cast<int>(this->Names.size()); }

  /** Writes the file; false (with an error) on bad parts or I/O failure. */
  bool Write();

protected:
  vtkMultiPartEXRWriter();
  ~vtkMultiPartEXRWriter() override;

  std::string FileName;
  bool HalfFloat = false;
  std::vector<std::string> Names, Comments;
  std::vector<vtkImageData*> Images;

private:
  vtkMultiPartEXRWriter(const vtkMultiPartEXRWriter&) = delete;
  void operator=(const vtkMultiPartEXRWriter&) = delete;
};

#endif
