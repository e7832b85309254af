#include "vtkTetrahedralMeshPreprocessor.h"
#include "tetflowCellTypeFacts.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCellTypes.h"
#include "vtkDataArray.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <vector>
#include <cmath>
#include <vector>

vtkStandardNewMacro(vtkTetrahedralMeshPreprocessor);

namespace
{
// Scalar value of tuple i: the component itself, or the magnitude of a vector.
inline double ScalarOf(vtkDataArray* array, vtkIdType i, int nc)
{
  if (nc == 1)
  {
    return array->GetComponent(i, 0);
  }
  double sum = 0.0;
  for (int c = 0; c < nc; ++c)
  {
    const double v = array->GetComponent(i, c);
    sum += v * v;
  }
  return std::sqrt(sum);
}

bool AllTetrahedra(vtkDataSet* input)
{
  auto* ug = vtkUnstructuredGrid::SafeDownCast(input);
  if (!ug)
  {
    return false;
  }
  vtkUnsignedCharArray* types = ug->GetCellTypesArray();
  if (!types)
  {
    return false;
  }
  const vtkIdType n = types->GetNumberOfValues();
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (types->GetValue(i) != VTK_TETRA)
    {
      return false;
    }
  }
  return true;
}
}

vtkTetrahedralMeshPreprocessor::vtkTetrahedralMeshPreprocessor()
  : DegenerateTolerance(1e-10)
{
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS_THEN_CELLS,
    vtkDataSetAttributes::SCALARS);
}

int vtkTetrahedralMeshPreprocessor::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

int vtkTetrahedralMeshPreprocessor::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  this->NumberOfInputCells = this->NumberOfTetrahedra = 0;
  this->NumberOfReorientedTetrahedra = this->NumberOfDegenerateTetrahedra = 0;
  this->NumberOfNaNTetrahedra = this->NumberOfIgnoredCells = 0;
  this->NumberOfNonFiniteTetrahedra = this->NumberOfDuplicateTetrahedra = 0;
  this->ScalarArrayName.clear();
  if (!input || input->GetNumberOfPoints() == 0 || input->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("The input has no points or no cells: nothing to render.");
    return 0;
  }
  this->NumberOfInputCells = input->GetNumberOfCells();

  // Choose the scalar: the requested array, else the active point scalars,
  // else the first point array, else the first cell array.
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* scalars = this->GetInputArrayToProcess(0, inputVector, association);
  vtkInformation* request = this->GetInputArrayInformation(0);
  const bool byName = request && request->Has(vtkDataObject::FIELD_NAME());
  if (!scalars && byName)
  {
    vtkErrorMacro("The input has no point or cell array named '"
      << request->Get(vtkDataObject::FIELD_NAME()) << "'.");
    return 0;
  }
  if (!scalars)
  {
    for (int a = 0; a < input->GetPointData()->GetNumberOfArrays() && !scalars; ++a)
    {
      scalars = input->GetPointData()->GetArray(a);
      association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
    }
    for (int a = 0; a < input->GetCellData()->GetNumberOfArrays() && !scalars; ++a)
    {
      scalars = input->GetCellData()->GetArray(a);
      association = vtkDataObject::FIELD_ASSOCIATION_CELLS;
    }
  }
  if (!scalars)
  {
    vtkErrorMacro("The input has no numeric point or cell array to render.");
    return 0;
  }
  this->CellScalars = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  this->ScalarArrayName = scalars->GetName() ? scalars->GetName() : "";
  const vtkIdType expected =
    this->CellScalars ? input->GetNumberOfCells() : input->GetNumberOfPoints();
  if (scalars->GetNumberOfTuples() != expected)
  {
    vtkErrorMacro("Array '" << this->ScalarArrayName << "' has " << scalars->GetNumberOfTuples()
                            << " tuples, expected " << expected << ".");
    return 0;
  }

  tetflow::CellTypeFacts types;

  // Connectivity that points outside the points is garbage: refuse it
  // before anything dereferences it.
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(input))
  {
    vtkCellArray* cellArray = grid->GetCells();
    const vtkIdType np = grid->GetNumberOfPoints();
    if (!cellArray || !grid->GetCellTypesArray() ||
      grid->GetCellTypesArray()->GetNumberOfTuples() != cellArray->GetNumberOfCells())
    {
      vtkErrorMacro("The unstructured grid's cells and cell types do not match.");
      return 0;
    }
    vtkDataArray* connectivity = cellArray->GetConnectivityArray();
    double range[2] = { 0.0, -1.0 };
    if (connectivity->GetNumberOfTuples() > 0)
    {
      connectivity->GetRange(range);
    }
    if (range[0] < 0 || range[1] >= static_cast<double>(np))
    {
      vtkErrorMacro("A cell references point " << static_cast<vtkIdType>(range[0] < 0 ? range[0] : range[1])
                                                << ", but the input has " << np << " points.");
      return 0;
    }
    // A cell with fewer points than its type has would be read past its
    // end (into the next cell's ids, or out of the array).
    for (vtkIdType c = 0; c < cellArray->GetNumberOfCells(); ++c)
    {
      const int type = grid->GetCellType(c);
      const vtkIdType size = cellArray->GetCellSize(c);
      if (types.Points(type) > 0 && size != types.Points(type))
      {
        vtkErrorMacro("Cell " << c << " (a " << vtkCellTypes::GetClassNameFromTypeId(type) << ") has " << size
                              << " points, not " << types.Points(type) << ".");
        return 0;
      }
    }
  }

  // Count the cells that cannot contribute volume (by their types: a
  // vtkPolyData's connectivity is not checked above).
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    const int type = input->GetCellType(c);
    if (type == VTK_EMPTY_CELL || types.Dimension(type) != 3)
    {
      ++this->NumberOfIgnoredCells;
    }
  }
  if (this->NumberOfIgnoredCells == this->NumberOfInputCells)
  {
    vtkErrorMacro("The input has no 3D cells (" << this->NumberOfInputCells
                                                << " cells, none of them volumetric).");
    return 0;
  }
  this->UpdateProgress(0.05);

  // Tetrahedralize with conforming diagonals.  The scalar and the original
  // cell id travel with the cells.
  vtkSmartPointer<vtkDataSet> copy;
  copy.TakeReference(input->NewInstance());
  copy->CopyStructure(input);
  vtkNew<vtkFloatArray> scalar;
  scalar->SetName("Scalars");
  const int nc = scalars->GetNumberOfComponents();
  scalar->SetNumberOfTuples(expected);
  for (vtkIdType i = 0; i < expected; ++i)
  {
    scalar->SetValue(i, static_cast<float>(ScalarOf(scalars, i, nc)));
  }
  vtkNew<vtkIdTypeArray> ids;
  ids->SetName("vtkOriginalCellIds");
  ids->SetNumberOfTuples(input->GetNumberOfCells());
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    ids->SetValue(c, c);
  }
  copy->GetCellData()->AddArray(ids);
  if (this->CellScalars)
  {
    copy->GetCellData()->SetScalars(scalar);
  }
  else
  {
    copy->GetPointData()->SetScalars(scalar);
  }

  vtkSmartPointer<vtkUnstructuredGrid> tets;
  if (AllTetrahedra(copy))
  {
    tets = vtkUnstructuredGrid::SafeDownCast(copy);
  }
  else
  {
    vtkNew<vtkDataSetTriangleFilter> triangulate;
    triangulate->TetrahedraOnlyOn();
    triangulate->SetInputData(copy);
    triangulate->Update();
    tets = triangulate->GetOutput();
  }
  this->UpdateProgress(0.5);

  vtkPoints* points = tets->GetPoints();
  vtkDataArray* tetScalars =
    this->CellScalars ? tets->GetCellData()->GetScalars() : tets->GetPointData()->GetScalars();
  auto* tetIds = vtkIdTypeArray::SafeDownCast(tets->GetCellData()->GetArray("vtkOriginalCellIds"));
  if (!points || !tetScalars || !tetIds)
  {
    vtkErrorMacro("Tetrahedralization lost the scalars or the points.");
    return 0;
  }

  const vtkIdType ncells = tets->GetNumberOfCells();
  struct Kept
  {
    std::array<vtkIdType, 4> V;
    vtkIdType Id;
    float Scalar;
  };
  std::vector<Kept> kept;
  kept.reserve(static_cast<size_t>(ncells));
  bool dropsPoints = false;  // some points may now be used by no tetrahedron
  const vtkIdType* pts = nullptr;
  vtkIdType npts = 0;
  const vtkIdType progressStep = std::max<vtkIdType>(1, ncells / 20);
  for (vtkIdType c = 0; c < ncells; ++c)
  {
    if (c % progressStep == 0)
    {
      this->UpdateProgress(0.5 + 0.4 * static_cast<double>(c) / static_cast<double>(ncells));
    }
    if (tets->GetCellType(c) != VTK_TETRA)
    {
      continue;
    }
    tets->GetCellPoints(c, npts, pts);
    vtkIdType v[4] = { pts[0], pts[1], pts[2], pts[3] };
    double p[4][3];
    bool finite = true;
    for (int k = 0; k < 4; ++k)
    {
      points->GetPoint(v[k], p[k]);
      finite = finite && std::isfinite(p[k][0]) && std::isfinite(p[k][1]) && std::isfinite(p[k][2]);
    }
    if (!finite)
    {
      ++this->NumberOfNonFiniteTetrahedra;
      dropsPoints = true;
      continue;
    }
    double e[3][3];
    double longest = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      for (int d = 0; d < 3; ++d)
      {
        e[k][d] = p[k + 1][d] - p[0][d];
      }
    }
    for (int a = 0; a < 4; ++a)
    {
      for (int b = a + 1; b < 4; ++b)
      {
        const double dx = p[a][0] - p[b][0], dy = p[a][1] - p[b][1], dz = p[a][2] - p[b][2];
        longest = std::max(longest, dx * dx + dy * dy + dz * dz);
      }
    }
    const double sixV = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
      e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
      e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    longest = std::sqrt(longest);
    if (!std::isfinite(sixV) || !std::isfinite(longest) ||
      std::fabs(sixV) <= this->DegenerateTolerance * longest * longest * longest)
    {
      ++this->NumberOfDegenerateTetrahedra;
      continue;
    }
    // A NaN or infinite scalar: the cell is transparent (dropped).
    bool bad = false;
    if (this->CellScalars)
    {
      bad = !std::isfinite(tetScalars->GetComponent(c, 0));
    }
    else
    {
      for (int k = 0; k < 4; ++k)
      {
        bad = bad || !std::isfinite(tetScalars->GetComponent(v[k], 0));
      }
    }
    if (bad)
    {
      ++this->NumberOfNaNTetrahedra;
      dropsPoints = true;
      continue;
    }
    if (sixV < 0.0)
    {
      std::swap(v[1], v[2]);
      ++this->NumberOfReorientedTetrahedra;
    }
    kept.push_back({ { v[0], v[1], v[2], v[3] }, tetIds->GetValue(c),
      this->CellScalars ? static_cast<float>(tetScalars->GetComponent(c, 0)) : 0.0f });
  }

  // The same four points twice: one tetrahedron given twice (its volume
  // would count double); the first is kept.
  {
    std::vector<std::pair<std::array<vtkIdType, 4>, size_t>> keys(kept.size());
    for (size_t i = 0; i < kept.size(); ++i)
    {
      keys[i].first = kept[i].V;
      std::sort(keys[i].first.begin(), keys[i].first.end());
      keys[i].second = i;
    }
    std::sort(keys.begin(), keys.end());
    std::vector<uint8_t> duplicate(kept.size(), 0);
    for (size_t i = 1; i < keys.size(); ++i)
    {
      if (keys[i].first == keys[i - 1].first)
      {
        duplicate[keys[i].second] = 1;
        ++this->NumberOfDuplicateTetrahedra;
      }
    }
    if (this->NumberOfDuplicateTetrahedra > 0)
    {
      size_t w = 0;
      for (size_t i = 0; i < kept.size(); ++i)
      {
        if (!duplicate[i])
        {
          kept[w++] = kept[i];
        }
      }
      kept.resize(w);
    }
  }
  this->UpdateProgress(0.95);

  // Where points are left unused (by dropped or absent cells), keep only
  // the used ones: bounds and scalar ranges are then those of what is
  // rendered, not of a stray point far away or a NaN.
  vtkSmartPointer<vtkPoints> outPoints = points;
  vtkSmartPointer<vtkDataArray> outScalars = tetScalars;
  if (!dropsPoints)
  {
    std::vector<uint8_t> used(static_cast<size_t>(points->GetNumberOfPoints()), 0);
    for (const Kept& t : kept)
    {
      for (vtkIdType v : t.V)
      {
        used[v] = 1;
      }
    }
    dropsPoints = std::find(used.begin(), used.end(), uint8_t(0)) != used.end();
  }
  if (dropsPoints)
  {
    std::vector<vtkIdType> map(static_cast<size_t>(points->GetNumberOfPoints()), -1);
    vtkIdType used = 0;
    for (Kept& t : kept)
    {
      for (vtkIdType& v : t.V)
      {
        if (map[v] < 0)
        {
          map[v] = used++;
        }
        v = map[v];
      }
    }
    outPoints = vtkSmartPointer<vtkPoints>::New();
    outPoints->SetDataType(points->GetDataType());
    outPoints->SetNumberOfPoints(used);
    if (!this->CellScalars)
    {
      outScalars.TakeReference(tetScalars->NewInstance());
      outScalars->SetName(tetScalars->GetName());
      outScalars->SetNumberOfComponents(1);
      outScalars->SetNumberOfTuples(used);
    }
    for (vtkIdType i = 0; i < static_cast<vtkIdType>(map.size()); ++i)
    {
      if (map[i] >= 0)
      {
        outPoints->SetPoint(map[i], points->GetPoint(i));
        if (!this->CellScalars)
        {
          outScalars->SetComponent(map[i], 0, tetScalars->GetComponent(i, 0));
        }
      }
    }
  }

  // 32-bit offsets and connectivity when the ids fit (20 bytes a
  // tetrahedron, not 40: this copy is held as long as the renderer is).
  vtkNew<vtkCellArray> cells;
  if (4 * static_cast<vtkIdType>(kept.size()) <= VTK_INT_MAX && outPoints->GetNumberOfPoints() <= VTK_INT_MAX)
  {
    cells->Use32BitStorage();
  }
  cells->AllocateExact(static_cast<vtkIdType>(kept.size()), 4 * static_cast<vtkIdType>(kept.size()));
  // (The ids in 32 bits where the input's cells allow: 4 bytes a
  // tetrahedron fewer.)
  vtkSmartPointer<vtkDataArray> keptIds;
  if (input->GetNumberOfCells() <= VTK_INT_MAX)
  {
    keptIds = vtkSmartPointer<vtkIntArray>::New();
  }
  else
  {
    keptIds = vtkSmartPointer<vtkIdTypeArray>::New();
  }
  keptIds->SetName("vtkOriginalCellIds");
  keptIds->SetNumberOfTuples(static_cast<vtkIdType>(kept.size()));
  vtkNew<vtkFloatArray> keptCellScalars;
  keptCellScalars->SetName("Scalars");
  if (this->CellScalars)
  {
    keptCellScalars->SetNumberOfTuples(static_cast<vtkIdType>(kept.size()));
  }
  for (size_t i = 0; i < kept.size(); ++i)
  {
    cells->InsertNextCell(4, kept[i].V.data());
    keptIds->SetTuple1(static_cast<vtkIdType>(i), static_cast<double>(kept[i].Id));
    if (this->CellScalars)
    {
      keptCellScalars->SetValue(static_cast<vtkIdType>(i), kept[i].Scalar);
    }
  }
  this->NumberOfTetrahedra = cells->GetNumberOfCells();

  output->SetPoints(outPoints);
  output->SetCells(VTK_TETRA, cells);
  output->GetCellData()->AddArray(keptIds);
  if (this->CellScalars)
  {
    output->GetCellData()->SetScalars(keptCellScalars);
  }
  else
  {
    output->GetPointData()->SetScalars(outScalars);
  }
  if (this->NumberOfTetrahedra == 0)
  {
    vtkWarningMacro("No renderable tetrahedra: " << this->NumberOfDegenerateTetrahedra
                                                 << " degenerate, " << this->NumberOfNaNTetrahedra
                                                 << " with NaN or infinite scalars, "
                                                 << this->NumberOfNonFiniteTetrahedra
                                                 << " with non-finite coordinates.");
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkTetrahedralMeshPreprocessor::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "DegenerateTolerance: " << this->DegenerateTolerance << "\n";
  os << indent << "NumberOfInputCells: " << this->NumberOfInputCells << "\n";
  os << indent << "NumberOfTetrahedra: " << this->NumberOfTetrahedra << "\n";
  os << indent << "NumberOfReorientedTetrahedra: " << this->NumberOfReorientedTetrahedra << "\n";
  os << indent << "NumberOfDegenerateTetrahedra: " << this->NumberOfDegenerateTetrahedra << "\n";
  os << indent << "NumberOfNaNTetrahedra: " << this->NumberOfNaNTetrahedra << "\n";
  os << indent << "NumberOfNonFiniteTetrahedra: " << this->NumberOfNonFiniteTetrahedra << "\n";
  os << indent << "NumberOfDuplicateTetrahedra: " << this->NumberOfDuplicateTetrahedra << "\n";
  os << indent << "NumberOfIgnoredCells: " << this->NumberOfIgnoredCells << "\n";
  os << indent << "CellScalars: " << this->CellScalars << "\n";
  os << indent << "ScalarArrayName: " << this->ScalarArrayName << "\n";
}
