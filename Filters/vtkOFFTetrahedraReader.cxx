#include "vtkOFFTetrahedraReader.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include "tetflowTextParser.h"

#include <cmath>
#include <limits>
#include <new>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkOFFTetrahedraReader);

// Reports a parse error at the current line of `file` and fails.
#define tetflowOFFError(x)                                                                         \
  do                                                                                               \
  {                                                                                                \
    vtkErrorMacro("Error reading '" << this->FileName << "', line " << file.LineNumber() << ": "  \
                                    << x << ".");                                                  \
    return 0;                                                                                      \
  } while (false)

namespace
{
// double -> float without undefined behaviour beyond the float range.
inline float ToFloat(double v)
{
  if (v > std::numeric_limits<float>::max())
  {
    return std::numeric_limits<float>::infinity();
  }
  if (v < -std::numeric_limits<float>::max())
  {
    return -std::numeric_limits<float>::infinity();
  }
  return static_cast<float>(v);
}

constexpr vtkIdType ProgressInterval = 1 << 16;
}

vtkOFFTetrahedraReader::vtkOFFTetrahedraReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkOFFTetrahedraReader::~vtkOFFTetrahedraReader()
{
  this->SetFileName(nullptr);
}

int vtkOFFTetrahedraReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  this->NumberOfVertices = this->NumberOfTetrahedra = 0;
  this->NumberOfScalars = 0;
  if (!output)
  {
    vtkErrorMacro("No output data object.");
    return 0;
  }
  output->Initialize();
  int ok = 0;
  try
  {
    ok = this->ReadFile(output);
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro("Out of memory reading '" << (this->FileName ? this->FileName : "") << "'.");
    ok = 0;
  }
  if (!ok)
  {
    output->Initialize();
    this->NumberOfVertices = this->NumberOfTetrahedra = 0;
    this->NumberOfScalars = 0;
  }
  return ok;
}

int vtkOFFTetrahedraReader::ReadFile(vtkUnstructuredGrid* output)
{
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    return 0;
  }
  tetflow::TextFile file;
  std::string why;
  if (!file.Read(this->FileName, why))
  {
    vtkErrorMacro("Cannot read '" << this->FileName << "': " << why << ".");
    return 0;
  }

  // Header: "nv nt" on one line, or "nv" and "nt" on two.
  if (!file.NextLine())
  {
    tetflowOFFError("the file is empty (expected the number of vertices)");
  }
  long long nv = 0, nt = 0;
  if (file.NumberOfTokens() == 2)
  {
    if (!file.ParseInteger(0, nv) || !file.ParseInteger(1, nt))
    {
      tetflowOFFError("expected the numbers of vertices and tetrahedra, found "
        << file.Quoted(0) << " " << file.Quoted(1));
    }
  }
  else if (file.NumberOfTokens() == 1)
  {
    if (!file.ParseInteger(0, nv))
    {
      tetflowOFFError("expected the number of vertices, found " << file.Quoted(0));
    }
    if (nv <= 0)
    {
      tetflowOFFError("invalid number of vertices " << nv);
    }
    if (!file.NextLine())
    {
      tetflowOFFError("unexpected end of file (expected the number of tetrahedra)");
    }
    if (file.NumberOfTokens() != 1 || !file.ParseInteger(0, nt))
    {
      tetflowOFFError("expected the number of tetrahedra alone on its line, found "
        << file.Quoted(0) << (file.NumberOfTokens() > 1 ? " ..." : ""));
    }
  }
  else
  {
    tetflowOFFError("expected the numbers of vertices and tetrahedra, found "
      << file.NumberOfTokens() << " values starting with " << file.Quoted(0));
  }
  if (nv <= 0)
  {
    tetflowOFFError("invalid number of vertices " << nv);
  }
  if (nt <= 0)
  {
    tetflowOFFError("invalid number of tetrahedra " << nt);
  }
  // Each vertex line holds at least "x y z\n", each tetrahedron "a b c d\n":
  // refuse counts the file cannot hold before allocating anything.
  const size_t remaining = file.RemainingBytes();
  if (!tetflow::CountFits(nv, 3, remaining) || !tetflow::CountFits(nt, 4, remaining) ||
    static_cast<unsigned long long>(nv) * 6 + static_cast<unsigned long long>(nt) * 8 >
      static_cast<unsigned long long>(remaining) + 2)
  {
    tetflowOFFError("the header declares " << nv << " vertices and " << nt
                                           << " tetrahedra, more than the remaining " << remaining
                                           << " bytes of the file can hold");
  }

  // Vertices.
  vtkNew<vtkDoubleArray> coordinates;
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(nv);
  if (coordinates->GetNumberOfTuples() != nv)
  {
    tetflowOFFError("cannot allocate " << nv << " vertices");
  }
  double* xyz = coordinates->GetPointer(0);
  std::vector<vtkSmartPointer<vtkFloatArray>> scalars;
  std::vector<float*> scalarValues;
  size_t valuesPerVertex = 0;
  for (vtkIdType i = 0; i < nv; ++i)
  {
    if (!file.NextLine())
    {
      tetflowOFFError("unexpected end of file after " << i << " of " << nv << " vertices");
    }
    const size_t n = file.NumberOfTokens();
    if (i == 0)
    {
      if (n < 3)
      {
        tetflowOFFError("vertex 0 has only " << n << " values (expected x y z [scalars])");
      }
      if (n > tetflow::TextFile::MaxTokens)
      {
        tetflowOFFError("vertex 0 has more than " << tetflow::TextFile::MaxTokens << " values");
      }
      valuesPerVertex = n;
      for (size_t s = 3; s < n; ++s)
      {
        vtkNew<vtkFloatArray> array;
        array->SetName(s == 3 ? "Scalar" : ("Scalar" + std::to_string(s - 3)).c_str());
        array->SetNumberOfValues(nv);
        if (array->GetNumberOfValues() != nv)
        {
          tetflowOFFError("cannot allocate " << nv << " scalars");
        }
        scalars.emplace_back(array);
        scalarValues.push_back(array->GetPointer(0));
      }
    }
    else if (n != valuesPerVertex)
    {
      tetflowOFFError("vertex " << i << " has " << n << " values, expected " << valuesPerVertex
                                << " like vertex 0");
    }
    for (size_t c = 0; c < 3; ++c)
    {
      double v;
      if (!file.ParseDouble(c, v))
      {
        tetflowOFFError("invalid number " << file.Quoted(c) << " at vertex " << i);
      }
      if (!std::isfinite(v))
      {
        tetflowOFFError("non-finite coordinate at vertex " << i << " (" << file.Quoted(c) << ")");
      }
      xyz[3 * i + c] = v;
    }
    for (size_t s = 0; s < scalarValues.size(); ++s)
    {
      double v;
      if (!file.ParseDouble(3 + s, v))
      {
        tetflowOFFError("invalid number " << file.Quoted(3 + s) << " at vertex " << i);
      }
      scalarValues[s][i] = ToFloat(v);
    }
    if (i % ProgressInterval == ProgressInterval - 1)
    {
      this->UpdateProgress(0.5 * static_cast<double>(i) / static_cast<double>(nv + nt));
      if (this->GetAbortExecute())
      {
        return 0;
      }
    }
  }

  // Tetrahedra.
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(nt + 1);
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(4 * nt);
  if (offsets->GetNumberOfValues() != nt + 1 || connectivity->GetNumberOfValues() != 4 * nt)
  {
    tetflowOFFError("cannot allocate " << nt << " tetrahedra");
  }
  vtkIdType* offset = offsets->GetPointer(0);
  vtkIdType* ids = connectivity->GetPointer(0);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (!file.NextLine())
    {
      tetflowOFFError("unexpected end of file after " << t << " of " << nt << " tetrahedra");
    }
    if (file.NumberOfTokens() != 4)
    {
      tetflowOFFError("tetrahedron " << t << " has " << file.NumberOfTokens()
                                     << " values, expected 4 vertex indices");
    }
    offset[t] = 4 * t;
    for (size_t k = 0; k < 4; ++k)
    {
      long long id;
      if (!file.ParseInteger(k, id))
      {
        tetflowOFFError("invalid vertex index " << file.Quoted(k) << " in tetrahedron " << t);
      }
      if (id < 0 || id >= nv)
      {
        tetflowOFFError("vertex index " << id << " out of range [0, " << nv - 1
                                        << "] in tetrahedron " << t);
      }
      ids[4 * t + k] = static_cast<vtkIdType>(id);
    }
    if (t % ProgressInterval == ProgressInterval - 1)
    {
      this->UpdateProgress(static_cast<double>(nv + t) / static_cast<double>(nv + nt));
      if (this->GetAbortExecute())
      {
        return 0;
      }
    }
  }
  offset[nt] = 4 * nt;
  if (file.NextLine())
  {
    vtkWarningMacro("Reading '" << this->FileName << "': ignoring the data after the last "
                                << "tetrahedron, from line " << file.LineNumber() << ".");
  }

  vtkNew<vtkPoints> points;
  points->SetData(coordinates);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  output->SetPoints(points);
  output->SetCells(VTK_TETRA, cells);
  for (size_t s = 0; s < scalars.size(); ++s)
  {
    if (s == 0)
    {
      output->GetPointData()->SetScalars(scalars[s]);
    }
    else
    {
      output->GetPointData()->AddArray(scalars[s]);
    }
  }
  this->NumberOfVertices = nv;
  this->NumberOfTetrahedra = nt;
  this->NumberOfScalars = static_cast<int>(scalars.size());
  this->UpdateProgress(1.0);
  return 1;
}

void vtkOFFTetrahedraReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "NumberOfVertices: " << this->NumberOfVertices << "\n";
  os << indent << "NumberOfTetrahedra: " << this->NumberOfTetrahedra << "\n";
  os << indent << "NumberOfScalars: " << this->NumberOfScalars << "\n";
}
