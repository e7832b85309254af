// What a cell type fixes, known without touching any cell's points: its
// dimension, and its number of points where the type has one number (a
// tetrahedron 4, a hexahedron 8, a quadratic tetrahedron 10; polygons,
// polyhedra and Lagrange or Bezier cells any).  Filters check each cell's size against it before reading
// the cell, since a tetrahedron with three ids would be read into the next
// cell's ids or past the end of the array.  Found once per type from a cell
// of that type made empty (vtkGenericCell), then looked up.

#ifndef tetflowCellTypeFacts_h
#define tetflowCellTypeFacts_h

#include "vtkCellType.h"
#include "vtkGenericCell.h"
#include "vtkNew.h"

#include <array>

namespace tetflow
{

class CellTypeFacts
{
public:
  /** The type's dimension (0-3), or -1 for a type VTK does not know. */
  int Dimension(int type) { return this->Learn(type).Dimension; }
  /** The type's number of points, or 0 where any number is allowed. */
  int Points(int type) { return this->Learn(type).Points; }

private:
  struct Facts
  {
    bool Known = false;
    int Dimension = -1, Points = 0;
  };
  const Facts& Learn(int type)
  {
    Facts& f = this->ByType[static_cast<unsigned char>(type)];
    if (!f.Known)
    {
      // (An unknown type becomes an empty cell: not the type asked for.)
      this->Probe->SetCellType(type);
      const bool known = this->Probe->GetCellType() == type;
      f.Dimension = known ? this->Probe->GetCellDimension() : -1;
      // (Higher-order types, Lagrange and Bezier, take any number: an
      // empty one reports its linear corners' count.)
      f.Points = known && type < VTK_HIGHER_ORDER_EDGE ? static_cast<int>(this->Probe->GetNumberOfPoints()) : 0;
      f.Known = true;
    }
    return f;
  }
  std::array<Facts, 256> ByType;
  vtkNew<vtkGenericCell> Probe;
};

}

#endif
