#include "vtkObjectSpacePartitioner.h"
#include "tetflowCellTypeFacts.h"

#include "vtkCell.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkIntArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPointSet.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <tuple>

vtkStandardNewMacro(vtkObjectSpacePartitioner);

namespace
{
double TriangleArea(const double a[3], const double b[3], const double c[3])
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
  return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

// The middle of box b along axis d (exactly its position where it has no
// width there; halves first, so that the sum cannot overflow).
double BoxCentre(const double* b, int d)
{
  return b[2 * d] == b[2 * d + 1] ? b[2 * d] : 0.5 * b[2 * d] + 0.5 * b[2 * d + 1];
}

// Whether box b, of some width along axis or not, has none across another
// axis at the bounds' face there: it then meets no slab's interior (each
// slab spans the bounds across the axis), and the placement gives the
// cell to the lowest slab holding its centre.
bool FlatOnBounds(const double* b, const double bounds[6], int axis)
{
  for (int d = 0; d < 3; ++d)
  {
    if (d != axis && b[2 * d] == b[2 * d + 1] && (b[2 * d] == bounds[2 * d] || b[2 * d] == bounds[2 * d + 1]))
    {
      return true;
    }
  }
  return false;
}

struct Partition
{
  const std::vector<double>* Costs;
  const std::vector<double>* CellBoxes;
  bool Fractional = false;  // a replicated cell costs a region its share inside it
  std::vector<double> Boxes;

  // Splits the cells that overlap `box` among `regions` boards.  The cut
  // balances the cost per board of the two sides, each counting the cells
  // that straddle the cut (they are replicated into both).
  void KdTree(const std::vector<vtkIdType>& cells, const double box[6], int regions)
  {
    if (regions == 1)
    {
      this->Boxes.insert(this->Boxes.end(), box, box + 6);
      return;
    }
    int axis = 0;
    for (int d = 1; d < 3; ++d)
    {
      if (box[2 * d + 1] - box[2 * d] > box[2 * axis + 1] - box[2 * axis])
      {
        axis = d;
      }
    }
    const int left = regions / 2, right = regions - left;
    const double cut = this->BalancedCut(cells, box, axis, left, right);
    double lo[6], hi[6];
    std::copy(box, box + 6, lo);
    std::copy(box, box + 6, hi);
    lo[2 * axis + 1] = cut;
    hi[2 * axis] = cut;
    std::vector<vtkIdType> below, above;
    for (vtkIdType c : cells)
    {
      const double* b = &(*this->CellBoxes)[6 * c];
      if (b[2 * axis] < cut)
      {
        below.push_back(c);
      }
      if (b[2 * axis + 1] > cut)
      {
        above.push_back(c);
      }
    }
    this->KdTree(below, lo, left);
    this->KdTree(above, hi, right);
  }

  // The cut x that makes cost(cells starting below x) / left equal to
  // cost(cells ending above x) / right: bisection over x, both sums from
  // sorted extents and prefix sums.
  double BalancedCut(const std::vector<vtkIdType>& cells, const double box[6], int axis, int left,
    int right) const
  {
    const double x0 = box[2 * axis], x1 = box[2 * axis + 1];
    if (cells.empty())
    {
      return x0 + (x1 - x0) * left / (left + right);
    }
    if (this->Fractional)
    {
      // Each cell weighs its cost times the part of its box inside this
      // node's box, split by the part of that clipped extent on each side.
      std::vector<double> weight(cells.size()), from(cells.size()), to(cells.size());
      for (size_t k = 0; k < cells.size(); ++k)
      {
        const double* b = &(*this->CellBoxes)[6 * cells[k]];
        double share = 1.0;
        for (int d = 0; d < 3; ++d)
        {
          const double width = b[2 * d + 1] - b[2 * d];
          if (width > 0.0)
          {
            share *= std::max(0.0, std::min(b[2 * d + 1], box[2 * d + 1]) - std::max(b[2 * d], box[2 * d])) / width;
          }
        }
        weight[k] = share * (*this->Costs)[cells[k]];
        from[k] = std::max(b[2 * axis], x0);
        to[k] = std::min(b[2 * axis + 1], x1);
      }
      auto balance = [&](double x) {
        double lo = 0.0, hi = 0.0;
        for (size_t k = 0; k < cells.size(); ++k)
        {
          const double width = to[k] - from[k];
          const double f = width > 0.0 ? std::min(1.0, std::max(0.0, (x - from[k]) / width))
                                       : (from[k] < x ? 1.0 : 0.0);
          lo += f * weight[k];
          hi += (1.0 - f) * weight[k];
        }
        return lo / left - hi / right;
      };
      double a = x0, b = x1;
      for (int it = 0; it < 50; ++it)
      {
        const double m = 0.5 * (a + b);
        (balance(m) < 0.0 ? a : b) = m;
      }
      const double cut = 0.5 * (a + b);
      return (cut > x0 && cut < x1) ? cut : 0.5 * (x0 + x1);
    }
    std::vector<std::pair<double, double>> starts, ends;
    starts.reserve(cells.size());
    ends.reserve(cells.size());
    for (vtkIdType c : cells)
    {
      const double* b = &(*this->CellBoxes)[6 * c];
      starts.emplace_back(b[2 * axis], (*this->Costs)[c]);
      ends.emplace_back(b[2 * axis + 1], (*this->Costs)[c]);
    }
    std::sort(starts.begin(), starts.end());
    std::sort(ends.begin(), ends.end());
    std::vector<double> startSum(starts.size() + 1, 0.0), endSum(ends.size() + 1, 0.0);
    for (size_t i = 0; i < starts.size(); ++i)
    {
      startSum[i + 1] = startSum[i] + starts[i].second;
      endSum[i + 1] = endSum[i] + ends[i].second;
    }
    auto below = [&](double x) {  // cells with start < x
      const size_t i = std::lower_bound(starts.begin(), starts.end(), std::make_pair(x, -1.0)) - starts.begin();
      return startSum[i];
    };
    auto above = [&](double x) {  // cells with end > x
      const size_t i = std::upper_bound(ends.begin(), ends.end(), std::make_pair(x, VTK_DOUBLE_MAX)) - ends.begin();
      return endSum.back() - endSum[i];
    };
    double a = x0, b = x1;
    for (int it = 0; it < 60; ++it)
    {
      const double m = 0.5 * (a + b);
      if (below(m) / left < above(m) / right)
      {
        a = m;
      }
      else
      {
        b = m;
      }
    }
    const double cut = 0.5 * (a + b);
    return (cut > x0 && cut < x1) ? cut : 0.5 * (x0 + x1);
  }

  // The slabs' R - 1 cuts along axis over bounds (the cells' boxes' union),
  // from the cells sorted once by start and by end.
  //   Fractional (area) cost: a cell spreads its cost evenly over its
  // extent (the other axes span the bounds, so its share there is 1), the
  // slabs' costs add up to the total, and slab r takes one board's share of
  // the cost left: BalancedCut(rest, box, axis, 1, R - r - 1) over the
  // cells left, from the cost below x of all the cells less that below the
  // cut before, made once (O(n log n + R log n), where R balanced cuts over
  // the cells left were O(n R)); rounding aside, the same cuts.
  //   Whole cells (a cell counts in every slab it overlaps): that greedy
  // share let the cells straddling each cut pile up, thin slab after thin
  // slab, and left the last slab most of the mesh (Blunt Fin at 100 slabs:
  // the largest slab 32x the mean).  The cuts instead minimize the largest
  // slab's count: the smallest T for which slabs of at most T cells, each
  // as wide as T allows, cover the axis in R (a count rises with the
  // slab's end and falls with its start, so each greedy cut lies no further
  // left for a larger T, and the slabs needed fall with T: a binary search
  // over T); slabs to spare split the fullest slab.  (What a slab holds:
  // FewestCellCuts.)
  std::vector<double> SlabCuts(const double bounds[6], int axis, int R) const
  {
    const std::vector<double>& boxes = *this->CellBoxes;
    const std::vector<double>& costs = *this->Costs;
    const size_t n = costs.size();
    const double x0 = bounds[2 * axis], x1 = bounds[2 * axis + 1];
    if (!this->Fractional)
    {
      std::vector<double> starts, ends, flat;
      for (size_t c = 0; c < n; ++c)
      {
        const double* b = &boxes[6 * c];
        const double from = b[2 * axis], to = b[2 * axis + 1];
        if (FlatOnBounds(b, bounds, axis))
        {
          flat.push_back(BoxCentre(b, axis));
        }
        else if (to > from)
        {
          starts.push_back(from);
          ends.push_back(to);
        }
        else
        {
          flat.push_back(from);
        }
      }
      std::sort(starts.begin(), starts.end());
      std::sort(ends.begin(), ends.end());
      std::sort(flat.begin(), flat.end());
      return FewestCellCuts(starts, ends, flat, x0, x1, R);
    }
    // (A cell flat on the bounds ends where it weighs, at its centre.)
    std::vector<double> ends(n);
    for (size_t c = 0; c < n; ++c)
    {
      const double* b = &boxes[6 * c];
      ends[c] = FlatOnBounds(b, bounds, axis) ? BoxCentre(b, axis) : b[2 * axis + 1];
    }
    std::sort(ends.begin(), ends.end());
    auto endingAtOrBelow = [&](double x) {
      return static_cast<size_t>(std::upper_bound(ends.begin(), ends.end(), x) - ends.begin());
    };
    // The cost below x of the cells of some width, a piecewise linear
    // function of x: its value at each breakpoint (a start or an end) and
    // its slope after it, the densities cost / width of the cells across.
    // The slope is summed with compensation (Neumaier's), since a thin
    // cell's huge density comes and goes (the difference of prefix sums of
    // densities lost all its digits there); the values add positive terms.
    // Cells of no width weigh their whole cost at their start, and so do
    // cells narrower than 2^-40 of the axis: their densities would swamp the
    // compensation (or overflow, for a width of a denormal), and their cost
    // moves by less than their width.  A cell flat on the bounds across
    // another axis weighs it at its centre, where the placement puts it
    // whole (FlatOnBounds).
    std::vector<std::pair<double, double>> events;  // (x, density change)
    std::vector<std::pair<double, double>> flat;    // (position, cost)
    events.reserve(2 * n);
    const double thin = std::ldexp(x1 - x0, -40);
    for (size_t c = 0; c < n; ++c)
    {
      const double* b = &boxes[6 * c];
      const double from = b[2 * axis], to = b[2 * axis + 1];
      if (FlatOnBounds(b, bounds, axis))
      {
        flat.emplace_back(BoxCentre(b, axis), costs[c]);
      }
      else if (to - from > thin && std::isfinite(costs[c] / (to - from)))
      {
        const double density = costs[c] / (to - from);
        events.emplace_back(from, density);
        events.emplace_back(to, -density);
      }
      else
      {
        flat.emplace_back(from, costs[c]);
      }
    }
    std::sort(events.begin(), events.end());
    std::sort(flat.begin(), flat.end());
    std::vector<double> at, value, slope, flatSum(flat.size() + 1, 0.0);
    {
      double sum = 0.0, compensation = 0.0, below = 0.0;
      for (size_t e = 0; e < events.size();)
      {
        const double x = events[e].first;
        if (!at.empty())
        {
          below += slope.back() * (x - at.back());
        }
        for (; e < events.size() && events[e].first == x; ++e)
        {
          const double d = events[e].second, t = sum + d;
          compensation += std::fabs(sum) >= std::fabs(d) ? (sum - t) + d : (d - t) + sum;
          sum = t;
        }
        at.push_back(x);
        value.push_back(below);
        slope.push_back(std::max(0.0, sum + compensation));
      }
    }
    for (size_t k = 0; k < flat.size(); ++k)
    {
      flatSum[k + 1] = flatSum[k] + flat[k].second;
    }
    // Every cell's cost below x (a cell of no width wholly if it starts
    // below x; if orEqual, at or below x).
    auto partBelow = [&](double x, bool orEqual) {
      const size_t k = std::upper_bound(at.begin(), at.end(), x) - at.begin();
      const double spread = k == 0 ? 0.0 : value[k - 1] + slope[k - 1] * (x - at[k - 1]);
      const size_t f = orEqual
        ? std::upper_bound(flat.begin(), flat.end(), x, [](double v, const std::pair<double, double>& p) {
            return v < p.first; }) - flat.begin()
        : std::lower_bound(flat.begin(), flat.end(), x, [](const std::pair<double, double>& p, double v) {
            return p.first < v; }) - flat.begin();
      return spread + flatSum[f];
    };
    const double fractionalTotal = (value.empty() ? 0.0 : value.back()) + flatSum.back();
    std::vector<double> cuts;
    double lo = x0;
    for (int r = 0; r < R - 1; ++r)
    {
      const int right = R - r - 1;
      const size_t removed = r == 0 ? 0 : endingAtOrBelow(lo);
      double cut;
      if (removed == n)
      {
        cut = lo + (x1 - lo) * 1 / (1 + right);
      }
      else
      {
        const double gone = r == 0 ? 0.0 : partBelow(lo, true);
        auto balance = [&](double x) {
          const double below = partBelow(x, false) - gone;
          return below / 1 - (fractionalTotal - gone - below) / right;
        };
        double a = lo, b = x1;
        for (int it = 0; it < 50; ++it)
        {
          const double m = 0.5 * (a + b);
          (balance(m) < 0.0 ? a : b) = m;
        }
        cut = 0.5 * (a + b);
      }
      if (removed != n && !(cut > lo && cut < x1))
      {
        cut = 0.5 * (lo + x1);
      }
      cuts.push_back(cut);
      lo = cut;
    }
    return cuts;
  }

  // SlabCuts for whole cells.  A cell of some width along the axis is in
  // the slabs it overlaps with positive length; a cell of none (flat) in
  // the lowest slab holding its position, as the placement puts it by its
  // box's centre; so is a cell flat across another axis on the bounds,
  // which meets no slab's interior (FlatOnBounds), at its centre's
  // position.  So slab (lo, x] holds
  // A(x) - B(lo): A(x) the cells starting below x and the flat ones at or
  // below x, B(lo) the cells ending at or below lo and the flat ones at or
  // below lo (the first slab, A(x)).  starts, ends, flat: sorted.
  static std::vector<double> FewestCellCuts(const std::vector<double>& starts, const std::vector<double>& ends,
    const std::vector<double>& flat, double x0, double x1, int R)
  {
    const size_t n = starts.size() + flat.size();
    // Each cell once, in the order A takes them in as x grows: (position,
    // 0) for a flat cell, counted from x = position on; (start, 1), counted
    // for x above its start.
    std::vector<std::pair<double, int>> taken;
    taken.reserve(n);
    for (const double v : flat)
    {
      taken.emplace_back(v, 0);
    }
    for (const double v : starts)
    {
      taken.emplace_back(v, 1);
    }
    std::sort(taken.begin(), taken.end());
    auto A = [&](double x) {
      return static_cast<size_t>(std::upper_bound(flat.begin(), flat.end(), x) - flat.begin()) +
        static_cast<size_t>(std::lower_bound(starts.begin(), starts.end(), x) - starts.begin());
    };
    auto B = [&](double lo) {
      return static_cast<size_t>(std::upper_bound(ends.begin(), ends.end(), lo) - ends.begin()) +
        static_cast<size_t>(std::upper_bound(flat.begin(), flat.end(), lo) - flat.begin());
    };
    auto count = [&](double a, double b) { return A(b) - (a == x0 ? 0 : B(a)); };
    // The greedy slabs of at most T cells: their cuts, or false if R do
    // not cover the axis.  The farthest cut from lo is just before the
    // (T + B(lo))-th cell taken: at a start (A excludes the cells starting
    // there), or just below a flat cell's position.
    auto greedy = [&](size_t T, std::vector<double>* cuts) {
      double lo = x0;
      size_t gone = 0;  // B(lo); the first slab loses none
      for (int r = 0; r < R; ++r)
      {
        if (n - gone <= T)
        {
          return true;  // the rest fits this slab, to x1
        }
        if (r == R - 1)
        {
          break;
        }
        const std::pair<double, int>& next = taken[T + gone];
        const double cut = next.second == 1 ? next.first : std::nextafter(next.first, -HUGE_VAL);
        if (!(cut > lo && cut < x1))
        {
          return false;  // the cells across lo alone are more than T
        }
        if (cuts)
        {
          cuts->push_back(cut);
        }
        lo = cut;
        gone = B(lo);
      }
      return false;
    };
    size_t lowT = 0, highT = n;  // greedy(highT) holds (one slab of all)
    while (highT - lowT > 1)
    {
      const size_t mid = lowT + (highT - lowT) / 2;
      (greedy(mid, nullptr) ? highT : lowT) = mid;
    }
    std::vector<double> cuts;
    greedy(highT, &cuts);
    // Slabs to spare: split the fullest (by count) at the middle cell's
    // position inside it, or at its middle without one.
    std::priority_queue<std::tuple<size_t, double, double>> slabs;
    {
      double a = x0;
      for (const double c : cuts)
      {
        slabs.emplace(count(a, c), a, c);
        a = c;
      }
      slabs.emplace(count(a, x1), a, x1);
    }
    while (static_cast<int>(cuts.size()) < R - 1 && !slabs.empty())
    {
      const auto [c, a, b] = slabs.top();
      slabs.pop();
      const size_t i0 = std::upper_bound(taken.begin(), taken.end(), std::make_pair(a, 1)) - taken.begin();
      const size_t i1 = std::lower_bound(taken.begin(), taken.end(), std::make_pair(b, 0)) - taken.begin();
      const double m = i1 > i0 ? taken[(i0 + i1) / 2].first : 0.5 * (a + b);
      if (!(m > a && m < b))
      {
        continue;  // (no double between a and b)
      }
      cuts.push_back(m);
      slabs.emplace(count(a, m), a, m);
      slabs.emplace(count(m, b), m, b);
    }
    std::sort(cuts.begin(), cuts.end());
    // (Only if no slab could be split: the axis has fewer than R doubles.)
    while (static_cast<int>(cuts.size()) < R - 1)
    {
      cuts.push_back(cuts.empty() ? 0.5 * (x0 + x1) : cuts.back());
    }
    return cuts;
  }
};
}

int vtkObjectSpacePartitioner::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

bool vtkObjectSpacePartitioner::GetRegionBox(int r, double box[6])
{
  if (r < 0 || 6 * static_cast<size_t>(r) + 6 > this->Boxes.size())
  {
    return false;
  }
  std::copy(&this->Boxes[6 * r], &this->Boxes[6 * r] + 6, box);
  return true;
}

int vtkObjectSpacePartitioner::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0]);
  vtkMultiBlockDataSet* output = vtkMultiBlockDataSet::GetData(outputVector);
  this->Boxes.clear();
  this->LoadBalance = this->ReplicationFactor = 0.0;
  const int R = this->NumberOfRegions;
  if (R < 1 || R > 4096)
  {
    vtkErrorMacro("NumberOfRegions " << R << " is outside 1..4096.");
    return 0;
  }
  if (!input || input->GetNumberOfCells() == 0 || input->GetNumberOfPoints() == 0)
  {
    vtkErrorMacro("The input has no cells to partition.");
    return 0;
  }
  const vtkIdType n = input->GetNumberOfCells();

  // Per cell: bounding box, cost.
  std::vector<double> boxes(6 * n), costs(n);
  {
    vtkNew<vtkGenericCell> cell;
    vtkNew<vtkIdList> ids;
    tetflow::CellTypeFacts types;
    const vtkIdType points = input->GetNumberOfPoints();
    for (vtkIdType c = 0; c < n; ++c)
    {
      input->GetCellPoints(c, ids);
      double* b = &boxes[6 * c];
      b[0] = b[2] = b[4] = VTK_DOUBLE_MAX;
      b[1] = b[3] = b[5] = -VTK_DOUBLE_MAX;
      const vtkIdType np = ids->GetNumberOfIds();
      // Every cell is checked before it is read: a region's cells are
      // those whose boxes meet it, and a box of NaN meets none (the cell
      // would be in no block) while an infinite one stretches the splits.
      const int type = input->GetCellType(c);
      if (np == 0 || (types.Points(type) > 0 && np != types.Points(type)))
      {
        vtkErrorMacro("Cell " << c << " has " << np << " points, which its type does not allow.");
        return 0;
      }
      double p[8][3];
      for (vtkIdType k = 0; k < np; ++k)
      {
        const vtkIdType id = ids->GetId(k);
        if (id < 0 || id >= points)
        {
          vtkErrorMacro("Cell " << c << " references point " << id << ", but the input has " << points
                                << " points.");
          return 0;
        }
        double x[3];
        input->GetPoint(id, x);
        if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
        {
          vtkErrorMacro("Cell " << c << " has a point that is not finite (point " << id << ").");
          return 0;
        }
        if (k < 8)
        {
          std::copy(x, x + 3, p[k]);
        }
        for (int d = 0; d < 3; ++d)
        {
          b[2 * d] = std::min(b[2 * d], x[d]);
          b[2 * d + 1] = std::max(b[2 * d + 1], x[d]);
        }
      }
      if (this->CostModel == COST_CELLS)
      {
        costs[c] = 1.0;
      }
      else if (np == 4 && input->GetCellType(c) == VTK_TETRA)
      {
        costs[c] = 0.25 * (TriangleArea(p[1], p[2], p[3]) + TriangleArea(p[0], p[2], p[3]) +
                            TriangleArea(p[0], p[1], p[3]) + TriangleArea(p[0], p[1], p[2]));
      }
      else
      {
        // Other cells: a quarter of the surface of their faces.
        input->GetCell(c, cell);
        double area = 0.0;
        for (int f = 0; f < cell->GetNumberOfFaces(); ++f)
        {
          vtkCell* face = cell->GetFace(f);
          vtkPoints* fp = face->GetPoints();
          for (vtkIdType k = 1; k + 1 < fp->GetNumberOfPoints(); ++k)
          {
            double a[3], bb[3], cc[3];
            fp->GetPoint(0, a);
            fp->GetPoint(k, bb);
            fp->GetPoint(k + 1, cc);
            area += TriangleArea(a, bb, cc);
          }
        }
        costs[c] = 0.25 * area;
      }
    }
  }
  this->UpdateProgress(0.3);

  // The regions, over the cells' boxes (the input's bounds also count
  // points no cell uses, which may be far away or infinite: infinite
  // bounds left every cell outside the regions).
  double bounds[6] = { boxes[0], boxes[1], boxes[2], boxes[3], boxes[4], boxes[5] };
  for (vtkIdType c = 1; c < n; ++c)
  {
    for (int d = 0; d < 3; ++d)
    {
      bounds[2 * d] = std::min(bounds[2 * d], boxes[6 * c + 2 * d]);
      bounds[2 * d + 1] = std::max(bounds[2 * d + 1], boxes[6 * c + 2 * d + 1]);
    }
  }
  Partition part;
  part.Costs = &costs;
  part.CellBoxes = &boxes;
  part.Fractional = this->CostModel == COST_AREA;
  if (this->Method == KD_TREE)
  {
    std::vector<vtkIdType> order(n);
    std::iota(order.begin(), order.end(), 0);
    part.KdTree(order, bounds, R);
  }
  else
  {
    int axis = 0;
    for (int d = 1; d < 3; ++d)
    {
      if (bounds[2 * d + 1] - bounds[2 * d] > bounds[2 * axis + 1] - bounds[2 * axis])
      {
        axis = d;
      }
    }
    // The slabs along the longest axis (SlabCuts).
    double box[6];
    std::copy(bounds, bounds + 6, box);
    for (const double cut : part.SlabCuts(bounds, axis, R))
    {
      double slab[6];
      std::copy(box, box + 6, slab);
      slab[2 * axis + 1] = cut;
      part.Boxes.insert(part.Boxes.end(), slab, slab + 6);
      box[2 * axis] = cut;
    }
    part.Boxes.insert(part.Boxes.end(), box, box + 6);
  }
  this->Boxes = part.Boxes;
  this->UpdateProgress(0.5);

  // Every cell into every region its bounding box overlaps with positive volume
  // (a cell that only touches a region's face contributes nothing to it).
  // The regions are binned in a grid over the bounds (about two bins a
  // region's cube root along each axis), so that a cell tests the regions
  // of the bins its box meets, not all R: a region that overlaps the box
  // (or holds a point) is in a bin the box meets (the point's), since the
  // bins are monotone in each coordinate.  The same regions in the same
  // order of cells as testing all R.
  // (A coordinate is clamped into the bounds first, which keeps the
  // order, and halved, so that the width cannot overflow.)
  const int g = std::max(1, 2 * static_cast<int>(std::ceil(std::cbrt(static_cast<double>(R)))));
  auto binOf = [&](double x, int d) {
    const double lo = bounds[2 * d], hi = bounds[2 * d + 1];
    const double half = 0.5 * hi - 0.5 * lo;
    const double t = half > 0.0 ? (0.5 * std::min(hi, std::max(lo, x)) - 0.5 * lo) / half * g : 0.0;
    return t >= g ? g - 1 : static_cast<int>(t);  // (t >= 0: x clamped)
  };
  std::vector<std::vector<int>> binned(static_cast<size_t>(g) * g * g);
  for (int r = 0; r < R; ++r)
  {
    const double* q = &this->Boxes[6 * r];
    for (int k = binOf(q[4], 2); k <= binOf(q[5], 2); ++k)
    {
      for (int j = binOf(q[2], 1); j <= binOf(q[3], 1); ++j)
      {
        for (int i = binOf(q[0], 0); i <= binOf(q[1], 0); ++i)
        {
          binned[(static_cast<size_t>(k) * g + j) * g + i].push_back(r);
        }
      }
    }
  }
  std::vector<vtkIdType> testedBy(R, -1);  // the last cell that tested each region
  std::vector<int> overlapping;
  std::vector<std::vector<vtkIdType>> members(R);
  std::vector<double> regionCost(R, 0.0);
  vtkIdType placed = 0;
  for (vtkIdType c = 0; c < n; ++c)
  {
    const double* b = &boxes[6 * c];
    overlapping.clear();
    for (int k = binOf(b[4], 2); k <= binOf(b[5], 2); ++k)
    {
      for (int j = binOf(b[2], 1); j <= binOf(b[3], 1); ++j)
      {
        for (int i = binOf(b[0], 0); i <= binOf(b[1], 0); ++i)
        {
          for (int r : binned[(static_cast<size_t>(k) * g + j) * g + i])
          {
            if (testedBy[r] == c)
            {
              continue;
            }
            testedBy[r] = c;
            const double* q = &this->Boxes[6 * r];
            if (b[0] < q[1] && b[1] > q[0] && b[2] < q[3] && b[3] > q[2] && b[4] < q[5] && b[5] > q[4])
            {
              overlapping.push_back(r);
            }
          }
        }
      }
    }
    std::sort(overlapping.begin(), overlapping.end());
    for (int r : overlapping)
    {
      const double* q = &this->Boxes[6 * r];
      members[r].push_back(c);
      double share = 1.0;
      if (this->CostModel == COST_AREA)
      {
        // The region renders the part of the cell inside its box.
        for (int d = 0; d < 3; ++d)
        {
          const double width = b[2 * d + 1] - b[2 * d];
          if (width > 0.0)
          {
            share *= (std::min(b[2 * d + 1], q[2 * d + 1]) - std::max(b[2 * d], q[2 * d])) / width;
          }
        }
      }
      regionCost[r] += share * costs[c];
    }
    if (overlapping.empty())
    {
      // A flat cell on a region face or on the bounds: give it to the
      // first region (by index) that holds its box's centre (SlabCuts
      // counts it there).
      const double m[3] = { BoxCentre(b, 0), BoxCentre(b, 1), BoxCentre(b, 2) };
      int first = -1;
      for (int r : binned[(static_cast<size_t>(binOf(m[2], 2)) * g + binOf(m[1], 1)) * g + binOf(m[0], 0)])
      {
        const double* q = &this->Boxes[6 * r];
        if ((first < 0 || r < first) && m[0] >= q[0] && m[0] <= q[1] && m[1] >= q[2] && m[1] <= q[3] &&
          m[2] >= q[4] && m[2] <= q[5])
        {
          first = r;
        }
      }
      if (first >= 0)
      {
        members[first].push_back(c);
        regionCost[first] += costs[c];
      }
    }
  }
  for (const auto& m : members)
  {
    placed += static_cast<vtkIdType>(m.size());
  }
  const double mean = std::accumulate(regionCost.begin(), regionCost.end(), 0.0) / R;
  this->LoadBalance = mean > 0.0 ? *std::max_element(regionCost.begin(), regionCost.end()) / mean : 1.0;
  this->ReplicationFactor = static_cast<double>(placed) / n;
  this->UpdateProgress(0.7);

  // The blocks: shared points and point data, the region's cells.
  vtkPoints* points = nullptr;
  vtkNew<vtkPoints> copiedPoints;
  if (auto* ps = vtkPointSet::SafeDownCast(input))
  {
    points = ps->GetPoints();
  }
  else
  {
    copiedPoints->SetNumberOfPoints(input->GetNumberOfPoints());
    for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
    {
      copiedPoints->SetPoint(i, input->GetPoint(i));
    }
    points = copiedPoints;
  }
  output->SetNumberOfBlocks(R);
  vtkNew<vtkIdList> ids;
  for (int r = 0; r < R; ++r)
  {
    vtkNew<vtkUnstructuredGrid> block;
    block->SetPoints(points);
    block->GetPointData()->ShallowCopy(input->GetPointData());
    const vtkIdType m = static_cast<vtkIdType>(members[r].size());
    block->Allocate(m);
    block->GetCellData()->CopyAllocate(input->GetCellData(), m);
    vtkNew<vtkIdTypeArray> cellIds;
    cellIds->SetName("vtkOriginalCellIds");
    cellIds->SetNumberOfTuples(m);
    for (vtkIdType k = 0; k < m; ++k)
    {
      const vtkIdType c = members[r][k];
      input->GetCellPoints(c, ids);
      block->InsertNextCell(input->GetCellType(c), ids);
      block->GetCellData()->CopyData(input->GetCellData(), c, k);
      cellIds->SetValue(k, c);
    }
    block->GetCellData()->RemoveArray("vtkOriginalCellIds");
    block->GetCellData()->AddArray(cellIds);
    vtkNew<vtkIntArray> id;
    id->SetName("RegionId");
    id->InsertNextValue(r);
    vtkNew<vtkDoubleArray> box;
    box->SetName("RegionBox");
    box->SetNumberOfValues(6);
    for (int d = 0; d < 6; ++d)
    {
      box->SetValue(d, this->Boxes[6 * r + d]);
    }
    vtkNew<vtkDoubleArray> cost;
    cost->SetName("RegionCost");
    cost->InsertNextValue(regionCost[r]);
    block->GetFieldData()->AddArray(id);
    block->GetFieldData()->AddArray(box);
    block->GetFieldData()->AddArray(cost);
    output->SetBlock(r, block);
  }
  vtkNew<vtkDoubleArray> balance;
  balance->SetName("LoadBalance");
  balance->InsertNextValue(this->LoadBalance);
  vtkNew<vtkDoubleArray> replication;
  replication->SetName("ReplicationFactor");
  replication->InsertNextValue(this->ReplicationFactor);
  output->GetFieldData()->AddArray(balance);
  output->GetFieldData()->AddArray(replication);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkObjectSpacePartitioner::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfRegions: " << this->NumberOfRegions << "\n";
  os << indent << "Method: " << (this->Method == KD_TREE ? "kd-tree" : "slabs") << "\n";
  os << indent << "CostModel: " << (this->CostModel == COST_CELLS ? "cells" : "area") << "\n";
  os << indent << "LoadBalance: " << this->LoadBalance << "\n";
  os << indent << "ReplicationFactor: " << this->ReplicationFactor << "\n";
  os << indent << "RegionBoxes: " << this->Boxes.size() / 6 << "\n";
  for (size_t r = 0; r + 6 <= this->Boxes.size(); r += 6)
  {
    os << indent.GetNextIndent() << "(" << this->Boxes[r] << ", " << this->Boxes[r + 1] << ") (" << this->Boxes[r + 2]
       << ", " << this->Boxes[r + 3] << ") (" << this->Boxes[r + 4] << ", " << this->Boxes[r + 5] << ")\n";
  }
}
