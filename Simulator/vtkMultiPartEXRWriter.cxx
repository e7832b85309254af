#include "vtkMultiPartEXRWriter.h"

#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <ImfStringAttribute.h>
#include <half.h>

#include <atomic>
#include <cstdio>
#include <string>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

vtkStandardNewMacro(vtkMultiPartEXRWriter);

vtkMultiPartEXRWriter::vtkMultiPartEXRWriter() = default;

vtkMultiPartEXRWriter::~vtkMultiPartEXRWriter()
{
  this->RemoveAllParts();
}

void vtkMultiPartEXRWriter::AddPart(const char* name, vtkImageData* image, const char* comment)
{
  if (!name || !image)
  {
    vtkErrorMacro("A part needs a name and an image.");
    return;
  }
  image->Register(this);
  this->Names.emplace_back(name);
  this->Comments.emplace_back(comment ? comment : "");
  this->Images.push_back(image);
}

void vtkMultiPartEXRWriter::RemoveAllParts()
{
  for (vtkImageData* image : this->Images)
  {
    image->UnRegister(this);
  }
  this->Images.clear();
  this->Names.clear();
  this->Comments.clear();
}

bool vtkMultiPartEXRWriter::Write()
{
  if (this->FileName.empty() || this->Images.empty())
  {
    vtkErrorMacro("A file name and at least one part are required.");
    return false;
  }
  int dims[3];
  this->Images[0]->GetDimensions(dims);
  const int w = dims[0], h = dims[1];
  std::vector<std::vector<float>> pixels(this->Images.size());
  std::vector<std::vector<half>> halves(this->Images.size());
  for (size_t p = 0; p < this->Images.size(); ++p)
  {
    int d[3];
    this->Images[p]->GetDimensions(d);
    vtkDataArray* rgba = this->Images[p]->GetPointData()->GetScalars();
    if (d[0] != w || d[1] != h || d[2] != 1 || !rgba || rgba->GetNumberOfComponents() != 4 ||
      rgba->GetNumberOfTuples() != static_cast<vtkIdType>(w) * h)
    {
      vtkErrorMacro("Part '" << this->Names[p] << "' is not a " << w << " x " << h
                             << " image with 4-component scalars.");
      return false;
    }
    // OpenEXR's first scanline is the top one, VTK's the bottom one.
    pixels[p].resize(4 * static_cast<size_t>(w) * h);
    for (int j = 0; j < h; ++j)
    {
      for (int i = 0; i < w; ++i)
      {
        for (int c = 0; c < 4; ++c)
        {
          pixels[p][4 * (static_cast<size_t>(h - 1 - j) * w + i) + c] =
            static_cast<float>(rgba->GetComponent(static_cast<vtkIdType>(j) * w + i, c));
        }
      }
    }
    if (this->HalfFloat)
    {
      halves[p].assign(pixels[p].begin(), pixels[p].end());
    }
  }

  // Written under a temporary name beside the file and renamed when whole
  // (unique in the process too: two writers of one name do not share it),
  // except an existing file that is not a regular one (/dev/null, a FIFO),
  // written in place: a rename would replace it.
  struct stat status;
  const bool inPlace = ::stat(this->FileName.c_str(), &status) == 0 && !S_ISREG(status.st_mode);
  static std::atomic<unsigned> serial{ 0 };
  const std::string tmp = inPlace
    ? this->FileName
    : this->FileName + ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(serial++);
  try
  {
    std::vector<Imf::Header> headers;
    const Imf::PixelType type = this->HalfFloat ? Imf::HALF : Imf::FLOAT;
    for (size_t p = 0; p < this->Names.size(); ++p)
    {
      Imf::Header header(w, h);
      header.setName(this->Names[p]);
      if (!this->Comments[p].empty())
      {
        header.insert("comments", Imf::StringAttribute(this->Comments[p]));
      }
      header.setType(Imf::SCANLINEIMAGE);
      for (const char* channel : { "R", "G", "B", "A" })
      {
        header.channels().insert(channel, Imf::Channel(type));
      }
      headers.push_back(header);
    }
    Imf::MultiPartOutputFile file(tmp.c_str(), headers.data(), static_cast<int>(headers.size()));
    for (size_t p = 0; p < headers.size(); ++p)
    {
      Imf::FrameBuffer frame;
      const char* names[4] = { "R", "G", "B", "A" };
      const size_t size = this->HalfFloat ? sizeof(half) : sizeof(float);
      char* base = this->HalfFloat ? reinterpret_cast<char*>(halves[p].data())
                                   : reinterpret_cast<char*>(pixels[p].data());
      for (int c = 0; c < 4; ++c)
      {
        frame.insert(names[c], Imf::Slice(type, base + c * size, 4 * size, 4 * size * w));
      }
      Imf::OutputPart part(file, static_cast<int>(p));
      part.setFrameBuffer(frame);
      part.writePixels(h);
    }
  }
  catch (const std::exception& e)
  {
    if (!inPlace)
    {
      std::remove(tmp.c_str());
    }
    vtkErrorMacro("Cannot write '" << this->FileName << "': " << e.what());
    return false;
  }
  if (inPlace)
  {
    return true;
  }
  // On disk before the rename, so that a crash after it cannot leave an
  // empty or partial file under the name.
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0)
  {
    ::close(fd);
  }
  if (!synced)
  {
    std::remove(tmp.c_str());
    vtkErrorMacro("Cannot write '" << this->FileName << "' (it could not be flushed to disk).");
    return false;
  }
  if (std::rename(tmp.c_str(), this->FileName.c_str()) != 0)
  {
    std::remove(tmp.c_str());
    vtkErrorMacro("Cannot write '" << this->FileName << "' (rename failed).");
    return false;
  }
  return true;
}

void vtkMultiPartEXRWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
  os << indent << "HalfFloat: " << this->HalfFloat << "\n";
  os << indent << "Parts: " << this->Names.size() << "\n";
}
