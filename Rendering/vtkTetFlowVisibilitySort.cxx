#include "vtkTetFlowVisibilitySort.h"
#include "tetflowRadixSort.h"
#include "tetflowPreparedMesh.h"

#include "vtkCamera.h"
#include "vtkDataSet.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrix4x4.h"

#include <algorithm>
#include <cmath>
#include <thread>

vtkTetFlowVisibilitySort::vtkTetFlowVisibilitySort()
  : RadixScratch(new tetflow::RadixSortScratch)
  , Mesh(new tetflow::PreparedMesh)
  , Cells(vtkIdTypeArray::New())
{
}

vtkTetFlowVisibilitySort::~vtkTetFlowVisibilitySort()
{
  this->Cells->Delete();
}

tetflow::ViewPoint vtkTetFlowVisibilitySort::MakeViewPoint(vtkCamera* camera, vtkMatrix4x4* modelToWorld)
{
  tetflow::ViewPoint view;
  view.Parallel = camera->GetParallelProjection() != 0;
  double eye[4] = { 0, 0, 0, 1 }, dir[4] = { 0, 0, 0, 0 };
  camera->GetPosition(eye);
  camera->GetDirectionOfProjection(dir);
  if (modelToWorld)
  {
    vtkNew<vtkMatrix4x4> inverse;
    vtkMatrix4x4::Invert(modelToWorld, inverse);
    inverse->MultiplyPoint(eye, eye);
    inverse->MultiplyPoint(dir, dir);
    if (eye[3] != 0.0)
    {
      for (int d = 0; d < 3; ++d)
      {
        eye[d] /= eye[3];
      }
    }
  }
  const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  for (int d = 0; d < 3; ++d)
  {
    view.Eye[d] = eye[d];
    view.Direction[d] = len > 0.0 ? dir[d] / len : (d == 2 ? -1.0 : 0.0);
  }
  return view;
}

void vtkTetFlowVisibilitySort::InitTraversal()
{
  this->Order.clear();
  this->Position = 0;
  if (!this->Input || !this->Camera)
  {
    vtkErrorMacro("A visibility sort needs an input and a camera.");
    return;
  }
  if (this->MeshInput != this->Input || this->MeshTime < this->Input->GetMTime())
  {
    std::string error;
    if (!this->Mesh->Build(this->Input, nullptr, error))
    {
      vtkErrorMacro("Cannot sort the input: " << error);
      return;
    }
    this->MeshInput = this->Input;
    this->MeshTime = this->Input->GetMTime();
  }
  const tetflow::ViewPoint view = MakeViewPoint(this->Camera, this->ModelTransform);
  this->ComputeOrder(*this->Mesh, view, this->Order);
  if (this->Direction == vtkVisibilitySort::BACK_TO_FRONT)
  {
    std::reverse(this->Order.begin(), this->Order.end());
  }
}

vtkIdTypeArray* vtkTetFlowVisibilitySort::GetNextCells()
{
  const vtkIdType remaining = static_cast<vtkIdType>(this->Order.size()) - this->Position;
  if (remaining <= 0)
  {
    return nullptr;
  }
  const vtkIdType n = std::min<vtkIdType>(remaining, std::max(1, this->MaxCellsReturned));
  this->Cells->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    this->Cells->SetValue(i, this->Mesh->CellIds[this->Order[this->Position + i]]);
  }
  this->Position += n;
  return this->Cells;
}

vtkIdType vtkTetFlowVisibilitySort::WaitForOrder(vtkIdType have) const
{
  vtkIdType ready;
  for (int spins = 0; (ready = this->Published.load(std::memory_order_acquire)) <= have; ++spins)
  {
    // The producer is on the other core, a few microseconds from its next
    // publication: wait without taking memory traffic from it; then, in
    // case both threads share one core, give it the core.
#if defined(__x86_64__) || defined(__i386__)
    if (spins < 4096)
    {
      __builtin_ia32_pause();
      continue;
    }
#endif
    std::this_thread::yield();
  }
  return ready;
}

size_t vtkTetFlowVisibilitySort::MemoryBytes() const
{
  return this->RadixScratch->MemoryBytes() + tetflow::VectorBytes(this->Order) + this->Mesh->MemoryBytes();
}

void vtkTetFlowVisibilitySort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfCycleBreaks: " << this->NumberOfCycleBreaks << "\n";
}
