// vtkCompositionNetworkVolumeMapper in an ordinary VTK pipeline: a legacy
// .vtk unstructured grid, a transfer function, a render window, and a PNG
// of the result.
//
//   tetflow_mapper_example ../shared/data/vtkdata_small/post.vtk post.png
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCompositionNetworkVolumeMapper.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkDataSetReader.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"

#include <cmath>
#include <iostream>

int main(int argc, char* argv[])
{
  if (argc < 3)
  {
    std::cerr << "usage: " << argv[0] << " INPUT.vtk OUTPUT.png\n";
    return 2;
  }
  vtkNew<vtkDataSetReader> reader;
  reader->SetFileName(argv[1]);
  reader->ReadAllScalarsOn();
  reader->Update();
  auto* data = vtkDataSet::SafeDownCast(reader->GetOutput());
  if (data && !data->GetPointData()->GetScalars() && data->GetPointData()->GetNumberOfArrays() > 0)
  {
    data->GetPointData()->SetActiveScalars(data->GetPointData()->GetArrayName(0));
  }
  if (!data || data->GetNumberOfCells() == 0 || !data->GetPointData()->GetScalars())
  {
    std::cerr << argv[1] << ": no cells or no point scalars\n";
    return 2;
  }
  double range[2];
  data->GetPointData()->GetScalars()->GetRange(range);
  double b[6];
  data->GetBounds(b);
  const double diagonal =
    std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));

  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.23, 0.30, 0.75);
  color->AddRGBPoint(0.5 * (range[0] + range[1]), 0.87, 0.87, 0.87);
  color->AddRGBPoint(range[1], 0.71, 0.02, 0.15);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.0);
  opacity->AddPoint(range[1], 1.0);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(diagonal / 10.0);

  vtkNew<vtkCompositionNetworkVolumeMapper> mapper;  // drop-in for vtkProjectedTetrahedraMapper
  mapper->SetInputData(data);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(0.1, 0.1, 0.12);
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Azimuth(30);
  renderer->GetActiveCamera()->Elevation(20);
  renderer->ResetCameraClippingRange();
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(512, 512);
  window->AddRenderer(renderer);
  window->Render();

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(argv[2]);
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  std::cout << "classes 1-4: " << mapper->GetClassCount(1) << " " << mapper->GetClassCount(2) << " "
            << mapper->GetClassCount(3) << " " << mapper->GetClassCount(4)
            << ", fragments: " << mapper->GetNumberOfFragments() << ", frame "
            << mapper->GetFrameTime() << " s\n";
  return 0;
}
