#include "vtkTetGenMeshReader.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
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
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkTetGenMeshReader);

// Reports a parse error at the current line of `file` (read from `name`) and fails.
#define tetflowTetGenError(x)                                                                      \
  do                                                                                               \
  {                                                                                                \
    vtkErrorMacro("Error reading '" << name << "', line " << file.LineNumber() << ": " << x       \
                                    << ".");                                                       \
    return 0;                                                                                      \
  } while (false)

namespace
{
constexpr vtkIdType ProgressInterval = 1 << 16;
// More attributes than this per point or element is taken for corruption.
constexpr long long MaxAttributes = 256;

bool EndsWith(const std::string& s, const char* suffix)
{
  const size_t n = std::char_traits<char>::length(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

// Optional header field `i` of the current line, `fallback` when absent.
bool HeaderField(const tetflow::TextFile& file, size_t i, long long fallback, long long& value)
{
  if (i >= file.NumberOfTokens())
  {
    value = fallback;
    return true;
  }
  return file.ParseInteger(i, value);
}

// Reads the next record "<index> values..." of a .node or .ele file: the
// indices must start at 0 or 1 and be consecutive, and the line must have
// perLine tokens.  On failure, message says why.
bool ReadIndexedRecord(tetflow::TextFile& file, const char* what, const char* whatPlural,
  vtkIdType i, vtkIdType n, size_t perLine, const std::string& layout, long long& base,
  long long& index, std::string& message)
{
  std::ostringstream out;
  if (!file.NextLine())
  {
    out << "unexpected end of file after " << i << " of " << n << " " << whatPlural;
  }
  else if (!file.ParseInteger(0, index))
  {
    out << "invalid " << what << " index " << file.Quoted(0);
  }
  else if (i == 0 && index != 0 && index != 1)
  {
    out << "the first " << what << " index is " << index << " (expected 0 or 1)";
  }
  else if (i != 0 && index != base + i)
  {
    out << what << " index " << index << " where " << base + i
        << " was expected (indices must be consecutive)";
  }
  else if (file.NumberOfTokens() != perLine)
  {
    out << what << " " << index << " has " << file.NumberOfTokens() - 1
        << " values after its index, expected " << perLine - 1 << " (" << layout << ")";
  }
  if (i == 0)
  {
    base = index;
  }
  message = out.str();
  return message.empty();
}
}

vtkTetGenMeshReader::vtkTetGenMeshReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkTetGenMeshReader::~vtkTetGenMeshReader()
{
  this->SetFileName(nullptr);
}

void vtkTetGenMeshReader::ResetCounts()
{
  this->NumberOfVertices = this->NumberOfTetrahedra = 0;
  this->NumberOfAttributes = this->NumberOfRegionAttributes = 0;
  this->NodesPerTetrahedron = this->IndexBase = 0;
}

int vtkTetGenMeshReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  this->ResetCounts();
  if (!output)
  {
    vtkErrorMacro("No output data object.");
    return 0;
  }
  output->Initialize();
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    return 0;
  }
  std::string base = this->FileName;
  if (EndsWith(base, ".node"))
  {
    base.resize(base.size() - 5);
  }
  else if (EndsWith(base, ".ele"))
  {
    base.resize(base.size() - 4);
  }
  int ok = 0;
  try
  {
    ok = this->ReadNodes(base + ".node", output) && this->ReadElements(base + ".ele", output);
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro("Out of memory reading '" << base << ".node/.ele'.");
    ok = 0;
  }
  if (!ok)
  {
    output->Initialize();
    this->ResetCounts();
  }
  return ok;
}

int vtkTetGenMeshReader::ReadNodes(const std::string& name, vtkUnstructuredGrid* output)
{
  tetflow::TextFile file;
  std::string why;
  if (!file.Read(name, why))
  {
    vtkErrorMacro("Cannot read '" << name << "': " << why << ".");
    return 0;
  }
  if (!file.NextLine())
  {
    tetflowTetGenError("the file is empty (expected the header '<#points> <dimension> "
                       "<#attributes> <#boundary markers>')");
  }
  long long np = 0, dim = 0, nattr = 0, markers = 0;
  if (file.NumberOfTokens() > 4 || !file.ParseInteger(0, np) || !HeaderField(file, 1, 3, dim) ||
    !HeaderField(file, 2, 0, nattr) || !HeaderField(file, 3, 0, markers))
  {
    tetflowTetGenError("expected the header '<#points> <dimension> <#attributes> "
                       "<#boundary markers>', found "
      << file.NumberOfTokens() << " values starting with " << file.Quoted(0));
  }
  if (np <= 0)
  {
    tetflowTetGenError("invalid number of points " << np);
  }
  if (dim != 3)
  {
    tetflowTetGenError("dimension " << dim << " is not supported (only 3D meshes)");
  }
  if (nattr < 0 || nattr > MaxAttributes)
  {
    tetflowTetGenError("invalid number of point attributes " << nattr);
  }
  if (markers != 0 && markers != 1)
  {
    tetflowTetGenError("invalid number of boundary markers " << markers << " (expected 0 or 1)");
  }
  const size_t perLine = static_cast<size_t>(4 + nattr + markers);
  if (!tetflow::CountFits(np, static_cast<long long>(perLine), file.RemainingBytes()))
  {
    tetflowTetGenError("the header declares " << np << " points, more than the remaining "
                                              << file.RemainingBytes()
                                              << " bytes of the file can hold");
  }

  vtkNew<vtkDoubleArray> coordinates;
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(np);
  if (coordinates->GetNumberOfTuples() != np)
  {
    tetflowTetGenError("cannot allocate " << np << " points");
  }
  double* xyz = coordinates->GetPointer(0);
  std::vector<vtkSmartPointer<vtkDoubleArray>> attributes;
  std::vector<double*> attributeValues;
  for (long long a = 0; a < nattr; ++a)
  {
    vtkNew<vtkDoubleArray> array;
    array->SetName(("Attribute" + std::to_string(a)).c_str());
    array->SetNumberOfValues(np);
    if (array->GetNumberOfValues() != np)
    {
      tetflowTetGenError("cannot allocate " << np << " point attributes");
    }
    attributes.emplace_back(array);
    attributeValues.push_back(array->GetPointer(0));
  }
  vtkNew<vtkIntArray> boundaryMarker;
  boundaryMarker->SetName("BoundaryMarker");
  if (markers)
  {
    boundaryMarker->SetNumberOfValues(np);
    if (boundaryMarker->GetNumberOfValues() != np)
    {
      tetflowTetGenError("cannot allocate " << np << " boundary markers");
    }
  }

  long long indexBase = 0;
  const std::string pointLayout = "x y z, " + std::to_string(nattr) + " attributes, " +
    std::to_string(markers) + " boundary markers";
  for (vtkIdType i = 0; i < np; ++i)
  {
    long long index = 0;
    std::string message;
    if (!ReadIndexedRecord(file, "point", "points", i, np, perLine, pointLayout, indexBase, index,
          message))
    {
      tetflowTetGenError(message);
    }
    for (size_t c = 0; c < 3; ++c)
    {
      double v;
      if (!file.ParseDouble(1 + c, v))
      {
        tetflowTetGenError("invalid number " << file.Quoted(1 + c) << " at vertex " << index);
      }
      if (!std::isfinite(v))
      {
        tetflowTetGenError(
          "non-finite coordinate at vertex " << index << " (" << file.Quoted(1 + c) << ")");
      }
      xyz[3 * i + c] = v;
    }
    for (size_t a = 0; a < attributeValues.size(); ++a)
    {
      if (!file.ParseDouble(4 + a, attributeValues[a][i]))
      {
        tetflowTetGenError("invalid attribute " << file.Quoted(4 + a) << " at vertex " << index);
      }
    }
    if (markers)
    {
      long long marker;
      if (!file.ParseInteger(perLine - 1, marker) || marker < std::numeric_limits<int>::min() ||
        marker > std::numeric_limits<int>::max())
      {
        tetflowTetGenError(
          "invalid boundary marker " << file.Quoted(perLine - 1) << " at vertex " << index);
      }
      boundaryMarker->SetValue(i, static_cast<int>(marker));
    }
    if (i % ProgressInterval == ProgressInterval - 1)
    {
      this->UpdateProgress(0.3 * static_cast<double>(i) / static_cast<double>(np));
      if (this->GetAbortExecute())
      {
        return 0;
      }
    }
  }
  if (file.NextLine())
  {
    vtkWarningMacro("Reading '" << name << "': ignoring the data after the last point, from line "
                                << file.LineNumber() << ".");
  }

  vtkNew<vtkPoints> points;
  points->SetData(coordinates);
  output->SetPoints(points);
  for (size_t a = 0; a < attributes.size(); ++a)
  {
    if (a == 0)
    {
      output->GetPointData()->SetScalars(attributes[a]);
    }
    else
    {
      output->GetPointData()->AddArray(attributes[a]);
    }
  }
  if (markers)
  {
    output->GetPointData()->AddArray(boundaryMarker);
  }
  this->NumberOfVertices = np;
  this->NumberOfAttributes = static_cast<int>(nattr);
  this->IndexBase = static_cast<int>(indexBase);
  return 1;
}

int vtkTetGenMeshReader::ReadElements(const std::string& name, vtkUnstructuredGrid* output)
{
  tetflow::TextFile file;
  std::string why;
  if (!file.Read(name, why))
  {
    vtkErrorMacro("Cannot read '" << name << "': " << why << ".");
    return 0;
  }
  if (!file.NextLine())
  {
    tetflowTetGenError("the file is empty (expected the header '<#tetrahedra> "
                       "<nodes per tetrahedron> <#region attributes>')");
  }
  long long nt = 0, npt = 0, nattr = 0;
  if (file.NumberOfTokens() > 3 || !file.ParseInteger(0, nt) || !HeaderField(file, 1, 4, npt) ||
    !HeaderField(file, 2, 0, nattr))
  {
    tetflowTetGenError("expected the header '<#tetrahedra> <nodes per tetrahedron> "
                       "<#region attributes>', found "
      << file.NumberOfTokens() << " values starting with " << file.Quoted(0));
  }
  if (nt <= 0)
  {
    tetflowTetGenError("invalid number of tetrahedra " << nt);
  }
  if (npt != 4 && npt != 10)
  {
    tetflowTetGenError("unsupported number of nodes per tetrahedron " << npt
                                                                      << " (expected 4 or 10)");
  }
  if (nattr < 0 || nattr > MaxAttributes)
  {
    tetflowTetGenError("invalid number of region attributes " << nattr);
  }
  const size_t perLine = static_cast<size_t>(1 + npt + nattr);
  if (!tetflow::CountFits(nt, static_cast<long long>(perLine), file.RemainingBytes()))
  {
    tetflowTetGenError("the header declares " << nt << " tetrahedra, more than the remaining "
                                              << file.RemainingBytes()
                                              << " bytes of the file can hold");
  }

  const long long np = this->NumberOfVertices;
  const long long nodeBase = this->IndexBase;
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(nt + 1);
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(4 * nt);
  if (offsets->GetNumberOfValues() != nt + 1 || connectivity->GetNumberOfValues() != 4 * nt)
  {
    tetflowTetGenError("cannot allocate " << nt << " tetrahedra");
  }
  vtkIdType* offset = offsets->GetPointer(0);
  vtkIdType* ids = connectivity->GetPointer(0);
  std::vector<vtkSmartPointer<vtkDoubleArray>> regions;
  std::vector<double*> regionValues;
  for (long long a = 0; a < nattr; ++a)
  {
    vtkNew<vtkDoubleArray> array;
    array->SetName(a == 0 ? "RegionAttribute" : ("RegionAttribute" + std::to_string(a)).c_str());
    array->SetNumberOfValues(nt);
    if (array->GetNumberOfValues() != nt)
    {
      tetflowTetGenError("cannot allocate " << nt << " region attributes");
    }
    regions.emplace_back(array);
    regionValues.push_back(array->GetPointer(0));
  }

  long long elementBase = 0;
  const std::string elementLayout =
    std::to_string(npt) + " nodes, " + std::to_string(nattr) + " region attributes";
  for (vtkIdType t = 0; t < nt; ++t)
  {
    long long index = 0;
    std::string message;
    if (!ReadIndexedRecord(file, "tetrahedron", "tetrahedra", t, nt, perLine, elementLayout,
          elementBase, index, message))
    {
      tetflowTetGenError(message);
    }
    offset[t] = 4 * t;
    for (size_t k = 0; k < static_cast<size_t>(npt); ++k)
    {
      long long id;
      if (!file.ParseInteger(1 + k, id))
      {
        tetflowTetGenError("invalid node index " << file.Quoted(1 + k) << " in tetrahedron " << index);
      }
      if (id < nodeBase || id - nodeBase >= np)
      {
        tetflowTetGenError("node index " << id << " out of range [" << nodeBase << ", "
                                         << nodeBase + np - 1 << "] in tetrahedron " << index);
      }
      if (k < 4)
      {
        ids[4 * t + k] = static_cast<vtkIdType>(id - nodeBase);
      }
    }
    for (size_t a = 0; a < regionValues.size(); ++a)
    {
      if (!file.ParseDouble(1 + npt + a, regionValues[a][t]))
      {
        tetflowTetGenError("invalid region attribute " << file.Quoted(1 + npt + a)
                                                       << " in tetrahedron " << index);
      }
    }
    if (t % ProgressInterval == ProgressInterval - 1)
    {
      this->UpdateProgress(0.3 + 0.7 * static_cast<double>(t) / static_cast<double>(nt));
      if (this->GetAbortExecute())
      {
        return 0;
      }
    }
  }
  offset[nt] = 4 * nt;
  if (file.NextLine())
  {
    vtkWarningMacro("Reading '" << name
                                << "': ignoring the data after the last tetrahedron, from line "
                                << file.LineNumber() << ".");
  }

  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  output->SetCells(VTK_TETRA, cells);
  for (const auto& array : regions)
  {
    output->GetCellData()->AddArray(array);
  }
  this->NumberOfTetrahedra = nt;
  this->NodesPerTetrahedron = static_cast<int>(npt);
  this->NumberOfRegionAttributes = static_cast<int>(nattr);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkTetGenMeshReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "NumberOfVertices: " << this->NumberOfVertices << "\n";
  os << indent << "NumberOfTetrahedra: " << this->NumberOfTetrahedra << "\n";
  os << indent << "NumberOfAttributes: " << this->NumberOfAttributes << "\n";
  os << indent << "NumberOfRegionAttributes: " << this->NumberOfRegionAttributes << "\n";
  os << indent << "NodesPerTetrahedron: " << this->NodesPerTetrahedron << "\n";
  os << indent << "IndexBase: " << this->IndexBase << "\n";
}
