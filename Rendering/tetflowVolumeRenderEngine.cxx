#include "tetflowVolumeRenderEngine.h"

#include "vtkCentroidVisibilitySort.h"
#include "vtkCircumsphereVisibilitySort.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkTopologicalVisibilitySort.h"
#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>

namespace tetflow
{

VolumeRenderEngine::VolumeRenderEngine()
  : Prepared(new PreparedMesh)
{
  this->Sorts[1] = vtkSmartPointer<vtkCircumsphereVisibilitySort>::New();
  this->Sorts[2] = vtkSmartPointer<vtkTopologicalVisibilitySort>::New();
  this->Sorts[3] = vtkSmartPointer<vtkCentroidVisibilitySort>::New();
}

VolumeRenderEngine::~VolumeRenderEngine() = default;

bool VolumeRenderEngine::SetInput(vtkDataSet* input, vtkDataArray* scalars, std::string& error)
{
  if (!input)
  {
    error = "no input";
    return false;
  }
  if (!scalars)
  {
    error = "the input has no scalars to render";
    return false;
  }
  const vtkMTimeType time = std::max(input->GetMTime(), scalars->GetMTime());
  if (input == this->PreparedInput && scalars == this->PreparedScalars && time <= this->PreparedTime)
  {
    return true;
  }
  this->PreparedInput = nullptr;
  if (!this->Prepared->Build(input, scalars, error))
  {
    return false;
  }
  this->PreparedInput = input;
  this->PreparedScalars = scalars;
  this->PreparedTime = time;
  this->TFProperty = nullptr;  // the scalar range may have changed
  this->SortReason.clear();
  return true;
}

bool VolumeRenderEngine::Render(vtkVolumeProperty* property, vtkCamera* camera,
  vtkMatrix4x4* modelToWorld, int width, int height, const float* depth, float* rgba,
  std::string& error)
{
  if (!this->PreparedInput)
  {
    error = "no prepared input";
    return false;
  }
  if (!property)
  {
    error = "no volume property";
    return false;
  }
  const PreparedMesh& mesh = *this->Prepared;
  if (this->TFProperty != property || this->TFTime < property->GetMTime() ||
    this->TFTime < property->GetScalarOpacity(0)->GetMTime() ||
    (property->GetColorChannels(0) == 3 &&
      this->TFTime < property->GetRGBTransferFunction(0)->GetMTime()) ||
    (property->GetColorChannels(0) == 1 &&
      this->TFTime < property->GetGrayTransferFunction(0)->GetMTime()))
  {
    this->TF.Build(property, mesh.ScalarRange);
    this->TFProperty = property;
    this->TFTime = std::max({ property->GetMTime(), property->GetScalarOpacity(0)->GetMTime(),
      property->GetColorChannels(0) == 3 ? property->GetRGBTransferFunction(0)->GetMTime()
                                         : property->GetGrayTransferFunction(0)->GetMTime() });
  }
  int method = static_cast<int>(this->Method);
  if (this->Method == SortMethod::Automatic)
  {
    const vtkIdType violations = mesh.DelaunayViolations();
    method = violations == 0 ? 1 : 2;
    this->SortReason = violations == 0
      ? std::string("the mesh is Delaunay (no interior face violates the empty-sphere test)")
      : std::to_string(violations) +
        " interior faces violate the empty-sphere test: the mesh is not Delaunay";
  }
  else
  {
    this->SortReason = "chosen by the user";
  }
  return this->Rasterizer.Render(mesh, this->TF, this->Sorts[method], camera, modelToWorld, width,
    height, depth, rgba, this->Stats, error);
}

}
