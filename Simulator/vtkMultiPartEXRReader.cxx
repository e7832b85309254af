#include "vtkMultiPartEXRReader.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkNew.h"
#include "vtkPointData.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputPart.h>
#include <ImfMultiPartInputFile.h>
#include <ImfStringAttribute.h>

#include <algorithm>
#include <string>

vtkStandardNewMacro(vtkMultiPartEXRReader);

bool vtkMultiPartEXRReader::ReadInformation()
{
  this->Names.clear();
  this->Comments.clear();
  this->HalfFloat.clear();
  try
  {
    Imf::MultiPartInputFile file(this->FileName.c_str());
    for (int p = 0; p < file.parts(); ++p)
    {
      const Imf::Header& header = file.header(p);
      this->Names.push_back(header.hasName() ? header.name() : "part " + std::to_string(p));
      const auto* comment = header.findTypedAttribute<Imf::StringAttribute>("comments");
      this->Comments.push_back(comment ? comment->value() : "");
      bool half = false;
      for (auto c = header.channels().begin(); c != header.channels().end(); ++c)
      {
        half = half || c.channel().type == Imf::HALF;
      }
      this->HalfFloat.push_back(half);
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot read '" << this->FileName << "': " << e.what());
    return false;
  }
  return true;
}

const char* vtkMultiPartEXRReader::GetPartName(int i)
{
  return (i >= 0 && i < this->GetNumberOfParts()) ? this->Names[i].c_str() : nullptr;
}

const char* vtkMultiPartEXRReader::GetPartComment(int i)
{
  return (i >= 0 && i < this->GetNumberOfParts()) ? this->Comments[i].c_str() : nullptr;
}

bool vtkMultiPartEXRReader::GetPartHalfFloat(int i)
{
  return i >= 0 && i < this->GetNumberOfParts() && this->HalfFloat[i];
}

bool vtkMultiPartEXRReader::GetPart(int i, vtkImageData* image)
{
  if (!image || i < 0 || i >= this->GetNumberOfParts())
  {
    vtkErrorMacro("No part " << i << ".");
    return false;
  }
  try
  {
    Imf::MultiPartInputFile file(this->FileName.c_str());
    // (The names and comments are those ReadInformation() found: a file
    // rewritten since would hand out one part under another's name.)
    const Imf::Header& header = file.header(std::min(i, file.parts() - 1));
    if (file.parts() != this->GetNumberOfParts() ||
      (header.hasName() ? header.name() : "part " + std::to_string(i)) != this->Names[i])
    {
      vtkErrorMacro("'" << this->FileName << "' changed since ReadInformation(): read its information again.");
      return false;
    }
    Imf::InputPart part(file, i);
    const Imath::Box2i window = part.header().dataWindow();
    const int w = window.max.x - window.min.x + 1, h = window.max.y - window.min.y + 1;
    std::vector<float> pixels(4 * static_cast<size_t>(w) * h);
    Imf::FrameBuffer frame;
    const char* names[4] = { "R", "G", "B", "A" };
    char* base = reinterpret_cast<char*>(pixels.data()) -
      (static_cast<ptrdiff_t>(window.min.x) + static_cast<ptrdiff_t>(window.min.y) * w) * 4 * sizeof(float);
    for (int c = 0; c < 4; ++c)
    {
      frame.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), 4 * sizeof(float),
                               4 * sizeof(float) * w, 1, 1, c == 3 ? 1.0 : 0.0));
    }
    part.setFrameBuffer(frame);
    part.readPixels(window.min.y, window.max.y);
    image->SetDimensions(w, h, 1);
    vtkNew<vtkFloatArray> rgba;
    rgba->SetName("RGBA");
    rgba->SetNumberOfComponents(4);
    rgba->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
    for (int j = 0; j < h; ++j)
    {
      for (int k = 0; k < 4 * w; ++k)
      {
        rgba->SetValue(4 * static_cast<vtkIdType>(j) * w + k, pixels[4 * static_cast<size_t>(h - 1 - j) * w + k]);
      }
    }
    image->GetPointData()->SetScalars(rgba);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot read part " << i << " of '" << this->FileName << "': " << e.what());
    return false;
  }
  return true;
}

void vtkMultiPartEXRReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
  os << indent << "Parts: " << this->Names.size() << "\n";
}
