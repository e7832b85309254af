// libFuzzer target: arbitrary connectivity and coordinates through step I
// (vtkTetrahedralMeshPreprocessor) and, when anything survives, a small
// render (vtkCompositionNetworkImageFilter, 1-3 boards): points may be NaN,
// infinite or huge, cells of any type may point anywhere.  It must never
// crash, and an image it makes is finite.
#include "FuzzInput.h"
#include "vtkCamera.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkCompositionNetworkImageFilter.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkTetrahedralMeshPreprocessor.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  fuzz::Quiet();
  FuzzedDataProvider in(data, size);
  const int npoints = in.ConsumeIntegralInRange<int>(1, 40);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName("s");
  for (int i = 0; i < npoints; ++i)
  {
    const bool wild = in.ConsumeIntegralInRange<int>(0, 15) == 0;
    double p[3];
    for (double& v : p)
    {
      v = wild ? in.ConsumeFloatingPoint<double>() : in.ConsumeFloatingPointInRange<double>(-2.0, 2.0);
    }
    points->InsertNextPoint(p);
    scalars->InsertNextValue(wild ? in.ConsumeFloatingPoint<float>() : in.ConsumeProbability<float>());
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->GetPointData()->SetScalars(scalars);
  static const int types[] = { VTK_TETRA, VTK_TETRA, VTK_TETRA, VTK_HEXAHEDRON, VTK_WEDGE, VTK_PYRAMID,
    VTK_VOXEL, VTK_TRIANGLE, VTK_VERTEX };
  static const int sizes[] = { 4, 4, 4, 8, 6, 5, 8, 3, 1 };
  const int ncells = in.ConsumeIntegralInRange<int>(0, 40);
  for (int c = 0; c < ncells && in.remaining_bytes() > 0; ++c)
  {
    const int k = in.ConsumeIntegralInRange<int>(0, 8);
    vtkIdType ids[8];
    for (int j = 0; j < sizes[k]; ++j)
    {
      ids[j] = in.ConsumeIntegralInRange<int>(in.ConsumeBool() ? -1 : 0, npoints - (in.ConsumeBool() ? 0 : 1));
    }
    grid->InsertNextCell(types[k], sizes[k], ids);
  }
  vtkNew<vtkTetrahedralMeshPreprocessor> pre;
  pre->SetInputData(grid);
  pre->Update();
  vtkUnstructuredGrid* tets = pre->GetOutput();
  if (!tets || tets->GetNumberOfCells() == 0)
  {
    return 0;
  }
  double b[6];
  tets->GetBounds(b);
  vtkNew<vtkCamera> camera;
  const double c[3] = { (b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2 };
  const double d = std::max({ b[1] - b[0], b[3] - b[2], b[5] - b[4], 1e-3 });
  camera->SetFocalPoint(c);
  camera->SetPosition(c[0] + in.ConsumeFloatingPointInRange<double>(-3, 3) * d, c[1] - 2.5 * d,
    c[2] + in.ConsumeFloatingPointInRange<double>(-3, 3) * d);
  camera->SetViewUp(0, 0, 1);
  camera->SetParallelProjection(in.ConsumeBool());
  camera->SetParallelScale(d);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.1, 0.2, 0.9);
  color->AddRGBPoint(1.0, 0.9, 0.1, 0.1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(1.0, 1.0);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(d / 4);
  vtkNew<vtkCompositionNetworkImageFilter> render;
  render->SetInputData(tets);
  render->SetCamera(camera);
  render->SetVolumeProperty(property);
  render->SetSize(24, 20);
  render->SetNumberOfRenderers(in.ConsumeIntegralInRange<int>(1, 3));
  render->SetSortMethod(in.ConsumeIntegralInRange<int>(0, 3));
  render->Update();
  vtkImageData* image = render->GetOutput();
  if (image && image->GetPointData()->GetScalars())
  {
    auto* rgba = vtkFloatArray::SafeDownCast(image->GetPointData()->GetScalars());
    for (vtkIdType i = 0; rgba && i < 4 * rgba->GetNumberOfTuples(); ++i)
    {
      const float v = rgba->GetValue(i);
      if (!std::isfinite(v) || v < -1e-3f || v > 1.001f)
      {
        std::fprintf(stderr, "pixel %lld component %lld is %g (bounds %g..%g %g..%g %g..%g)\n",
          static_cast<long long>(i / 4), static_cast<long long>(i % 4), v, b[0], b[1], b[2], b[3], b[4], b[5]);
        std::abort();  // an image that is not a premultiplied colour
      }
    }
  }
  return 0;
}
