#include "tetflowProjectedTetrahedraRasterizer.h"
#include "tetflowFragmentBatch.h"
#include "tetflowPreparedMesh.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace tetflow
{
namespace
{
double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Vec2
{
  double X, Y;
};

inline double Orient(const Vec2& a, const Vec2& b, const Vec2& c)
{
  return (b.X - a.X) * (c.Y - a.Y) - (b.Y - a.Y) * (c.X - a.X);
}

// Affine function of the pixel indices: f(i, j) = C + X i + Y j, summed
// row part first so that the compiler hoists it out of the span loops.
struct Affine
{
  double C, X, Y;
  double operator()(double i, double j) const { return (C + Y * j) + X * i; }
};

// The view: pixel (i, j)'s ray is o(i, j) + t d(i, j), t in [0, 1] from the
// near to the far plane, both affine in (i, j), in model coordinates.
struct RayFrame
{
  double O[3][3];  // [axis][C, X, Y]
  double D[3][3];
  bool Parallel;
};

// What one tetrahedron needs per pixel: the four face planes as
// (numerator, denominator) of t, and the scalar s = S + t T along the ray.
struct TetSetup
{
  Affine Num[4], Den[4];
  Affine S, T;
};

// The plane of face (a, b, c), its normal pointing away from the opposite
// vertex o, as the ray parameter t = num / den of its crossing with the
// pixel's ray (num = n.(a - o(i, j)), den = n.d(i, j), both affine).
void FacePlane(const double* a, const double* b, const double* c, const double* o, const RayFrame& rf,
  Affine& num, Affine& den)
{
  const double ab[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double ac[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  double n[3] = { ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2],
    ab[0] * ac[1] - ab[1] * ac[0] };
  if (n[0] * (o[0] - a[0]) + n[1] * (o[1] - a[1]) + n[2] * (o[2] - a[2]) > 0.0)
  {
    n[0] = -n[0];
    n[1] = -n[1];
    n[2] = -n[2];
  }
  num.C = n[0] * (a[0] - rf.O[0][0]) + n[1] * (a[1] - rf.O[1][0]) + n[2] * (a[2] - rf.O[2][0]);
  num.X = -(n[0] * rf.O[0][1] + n[1] * rf.O[1][1] + n[2] * rf.O[2][1]);
  num.Y = -(n[0] * rf.O[0][2] + n[1] * rf.O[1][2] + n[2] * rf.O[2][2]);
  den.C = n[0] * rf.D[0][0] + n[1] * rf.D[1][0] + n[2] * rf.D[2][0];
  den.X = n[0] * rf.D[0][1] + n[1] * rf.D[1][1] + n[2] * rf.D[2][1];
  den.Y = n[0] * rf.D[0][2] + n[1] * rf.D[1][2] + n[2] * rf.D[2][2];
}

void SetupTet(const PreparedMesh& mesh, vtkIdType tet, const RayFrame& rf, TetSetup& ts)
{
  const int32_t* v = &mesh.Tets[4 * tet];
  const double* p[4] = { &mesh.Points[3 * v[0]], &mesh.Points[3 * v[1]], &mesh.Points[3 * v[2]],
    &mesh.Points[3 * v[3]] };
  for (int m = 0; m < 4; ++m)
  {
    FacePlane(p[(m + 1) % 4], p[(m + 2) % 4], p[(m + 3) % 4], p[m], rf, ts.Num[m], ts.Den[m]);
  }
  // Scalar gradient g from g . e_k = s_k - s_0.
  double g[3] = { 0, 0, 0 };
  double s0;
  if (mesh.CellScalars)
  {
    s0 = mesh.Scalars[tet];
  }
  else
  {
    s0 = mesh.Scalars[v[0]];
    double e[3][3], ds[3];
    for (int k = 0; k < 3; ++k)
    {
      for (int d = 0; d < 3; ++d)
      {
        e[k][d] = p[k + 1][d] - p[0][d];
      }
      ds[k] = static_cast<double>(mesh.Scalars[v[k + 1]]) - s0;
    }
    const double c12[3] = { e[1][1] * e[2][2] - e[1][2] * e[2][1],
      e[1][2] * e[2][0] - e[1][0] * e[2][2], e[1][0] * e[2][1] - e[1][1] * e[2][0] };
    const double c20[3] = { e[2][1] * e[0][2] - e[2][2] * e[0][1],
      e[2][2] * e[0][0] - e[2][0] * e[0][2], e[2][0] * e[0][1] - e[2][1] * e[0][0] };
    const double c01[3] = { e[0][1] * e[1][2] - e[0][2] * e[1][1],
      e[0][2] * e[1][0] - e[0][0] * e[1][2], e[0][0] * e[1][1] - e[0][1] * e[1][0] };
    const double det = e[0][0] * c12[0] + e[0][1] * c12[1] + e[0][2] * c12[2];
    if (det != 0.0)
    {
      for (int d = 0; d < 3; ++d)
      {
        g[d] = (ds[0] * c12[d] + ds[1] * c20[d] + ds[2] * c01[d]) / det;
      }
    }
  }
  ts.S.C = s0 + g[0] * (rf.O[0][0] - p[0][0]) + g[1] * (rf.O[1][0] - p[0][1]) +
    g[2] * (rf.O[2][0] - p[0][2]);
  ts.S.X = g[0] * rf.O[0][1] + g[1] * rf.O[1][1] + g[2] * rf.O[2][1];
  ts.S.Y = g[0] * rf.O[0][2] + g[1] * rf.O[1][2] + g[2] * rf.O[2][2];
  ts.T.C = g[0] * rf.D[0][0] + g[1] * rf.D[1][0] + g[2] * rf.D[2][0];
  ts.T.X = g[0] * rf.D[0][1] + g[1] * rf.D[1][1] + g[2] * rf.D[2][1];
  ts.T.Y = g[0] * rf.D[0][2] + g[1] * rf.D[1][2] + g[2] * rf.D[2][2];
}

struct ThreadStats
{
  vtkIdType ClassCounts[5] = { 0, 0, 0, 0, 0 };
  vtkIdType Triangles = 0;
  vtkIdType Fragments = 0;
  FragmentBatch Batch;  // this thread's fragments not yet integrated
};

struct TileContext
{
  const PreparedMesh* Mesh;
  const TransferFunction* TF;
  const RayFrame* Frame;
  const double* Screen;
  const int32_t* TileRange;
  const uint8_t* Clipped;
  const int32_t* TileStart;
  const int32_t* TileItems;
  const float* RayLength;  // per pixel |d(i, j)|
  const float* MinT;       // per pixel, or null (then 0)
  const float* MaxT;       // per pixel, or null (then 1)
  float* RGBA;
  int Width, Height, TileSize, TilesX;
};

// Queues the segment [tin, tout] of the pixel's ray, to be integrated and
// composited under the pixel (in this order) when the batch is flushed.
inline void ShadeSegment(const TileContext& ctx, const TetSetup& ts, int i, int j, double tin,
  double tout, ThreadStats& st)
{
  const size_t pix = static_cast<size_t>(j) * ctx.Width + i;
  const double tmin = ctx.MinT ? ctx.MinT[pix] : 0.0;
  if (tin < tmin)
  {
    tin = tmin;
  }
  const double tmax = ctx.MaxT ? ctx.MaxT[pix] : 1.0;
  if (tout > tmax)
  {
    tout = tmax;
  }
  if (!(tout > tin))
  {
    return;
  }
  float* out = ctx.RGBA + 4 * pix;
  if (out[3] >= 0.9999999f)
  {
    return;
  }
  const double s = ts.S(i, j), ds = ts.T(i, j);
  const double length = (tout - tin) * ctx.RayLength[pix];
  if (!(length < std::numeric_limits<double>::infinity()) || !std::isfinite(s) || !std::isfinite(ds))
  {
    return;  // overflowed view arithmetic (absurd coordinates): no fragment
  }
  if (st.Batch.Full())
  {
    st.Batch.Flush(*ctx.TF, ctx.RGBA);
  }
  st.Batch.Add(static_cast<int32_t>(pix), s + tin * ds, s + tout * ds, length);
  ++st.Fragments;
}

// Edge of a triangle as A x + B y + C >= 0 (inside), from a canonical
// endpoint order: the two triangles that share an edge compute the same
// coefficients up to an exact negation, hence the same crossing x = v of
// every pixel row, and the tie rule (a pixel exactly on the edge goes to
// the side the edge's direction picks) gives it to exactly one of them.
struct Edge
{
  double A, B, C, InvA;
  bool IncludeZero;
  void Set(const Vec2& p, const Vec2& q)
  {
    const bool swap = (q.X < p.X) || (q.X == p.X && q.Y < p.Y);
    const Vec2& a = swap ? q : p;
    const Vec2& b = swap ? p : q;
    A = -(b.Y - a.Y);
    B = (b.X - a.X);
    C = -(A * a.X + B * a.Y);
    InvA = A != 0.0 ? 1.0 / A : 0.0;
    if (swap)
    {
      A = -A;
      B = -B;
      C = -C;
      InvA = -InvA;
    }
    const double dx = q.X - p.X, dy = q.Y - p.Y;
    IncludeZero = dy > 0.0 || (dy == 0.0 && dx < 0.0);
  }
};

// Scan-converts triangle (a, b, c) within the rectangle, for the two faces
// f1, f2 that bound the tetrahedron over it.
void RasterTriangle(const TileContext& ctx, const TetSetup& ts, Vec2 a, Vec2 b, Vec2 c, int f1,
  int f2, int x0, int y0, int x1, int y1, ThreadStats& st)
{
  double area = Orient(a, b, c);
  if (area == 0.0)
  {
    return;
  }
  if (area < 0.0)
  {
    std::swap(b, c);
  }
  const int ix0 = std::max(x0, static_cast<int>(std::ceil(std::min({ a.X, b.X, c.X }))));
  const int ix1 = std::min(x1, static_cast<int>(std::floor(std::max({ a.X, b.X, c.X }))));
  const int iy0 = std::max(y0, static_cast<int>(std::ceil(std::min({ a.Y, b.Y, c.Y }))));
  const int iy1 = std::min(y1, static_cast<int>(std::floor(std::max({ a.Y, b.Y, c.Y }))));
  if (ix0 > ix1 || iy0 > iy1)
  {
    return;
  }
  Edge e[3];
  e[0].Set(a, b);
  e[1].Set(b, c);
  e[2].Set(c, a);
  const Affine& n1 = ts.Num[f1];
  const Affine& d1 = ts.Den[f1];
  const Affine& n2 = ts.Num[f2];
  const Affine& d2 = ts.Den[f2];
  for (int j = iy0; j <= iy1; ++j)
  {
    double lo = ix0, hi = ix1;
    bool empty = false;
    for (const Edge& edge : e)
    {
      const double r = -(edge.B * j + edge.C);  // inside: A x >= r
      if (edge.A > 0.0)
      {
        const double v = r * edge.InvA;  // x >= v
        lo = std::max(lo, edge.IncludeZero ? std::ceil(v) : std::floor(v) + 1.0);
      }
      else if (edge.A < 0.0)
      {
        const double v = r * edge.InvA;  // x <= v
        hi = std::min(hi, edge.IncludeZero ? std::floor(v) : std::ceil(v) - 1.0);
      }
      else if (!(r < 0.0 || (r == 0.0 && edge.IncludeZero)))
      {
        empty = true;
      }
    }
    if (empty || lo > hi)
    {
      continue;
    }
    const int i0 = static_cast<int>(lo), i1 = static_cast<int>(hi);
    for (int i = i0; i <= i1; ++i)
    {
      const double den1 = d1(i, j), den2 = d2(i, j);
      if (den1 == 0.0 || den2 == 0.0)
      {
        continue;
      }
      const double t1 = n1(i, j) / den1;
      const double t2 = n2(i, j) / den2;
      ShadeSegment(ctx, ts, i, j, std::min(t1, t2), std::max(t1, t2), st);
    }
  }
}

// General path: the ray against the four face half-spaces.
void RasterClipped(const TileContext& ctx, const TetSetup& ts, int x0, int y0, int x1, int y1,
  ThreadStats& st)
{
  for (int j = y0; j <= y1; ++j)
  {
    for (int i = x0; i <= x1; ++i)
    {
      double tin = 0.0, tout = std::numeric_limits<double>::infinity();
      bool empty = false;
      for (int m = 0; m < 4 && !empty; ++m)
      {
        const double num = ts.Num[m](i, j), den = ts.Den[m](i, j);
        if (den > 0.0)
        {
          tout = std::min(tout, num / den);
        }
        else if (den < 0.0)
        {
          tin = std::max(tin, num / den);
        }
        else
        {
          empty = num < 0.0;
        }
      }
      if (!empty && tout > tin)
      {
        ShadeSegment(ctx, ts, i, j, tin, tout, st);
      }
    }
  }
}

// Shirley-Tuchman classification and splitting (steps III-IV), then step VI.
// Returns the class (1-4), 0 when the projection has no area.
int ProjectAndRaster(const TileContext& ctx, vtkIdType tet, const TetSetup& ts, int x0, int y0,
  int x1, int y1, ThreadStats& st)
{
  const int32_t* v = &ctx.Mesh->Tets[4 * tet];
  Vec2 q[4];
  for (int k = 0; k < 4; ++k)
  {
    q[k] = { ctx.Screen[2 * v[k]], ctx.Screen[2 * v[k] + 1] };
  }
  // Classes 1, 3, 4: one vertex projects inside (or onto the boundary of)
  // the triangle of the other three; it is the thick vertex, and the
  // triangles fan from it to the three silhouette edges (some degenerate).
  for (int i = 0; i < 4; ++i)
  {
    const int j = (i + 1) % 4, k = (i + 2) % 4, l = (i + 3) % 4;
    const double A = Orient(q[j], q[k], q[l]);
    if (A == 0.0)
    {
      continue;
    }
    const double s1 = Orient(q[j], q[k], q[i]) * A;
    const double s2 = Orient(q[k], q[l], q[i]) * A;
    const double s3 = Orient(q[l], q[j], q[i]) * A;
    if (s1 >= 0.0 && s2 >= 0.0 && s3 >= 0.0)
    {
      // Triangle (i, u, w): faces opposite i (the far face) and opposite
      // the fourth vertex.
      RasterTriangle(ctx, ts, q[i], q[j], q[k], i, l, x0, y0, x1, y1, st);
      RasterTriangle(ctx, ts, q[i], q[k], q[l], i, j, x0, y0, x1, y1, st);
      RasterTriangle(ctx, ts, q[i], q[l], q[j], i, k, x0, y0, x1, y1, st);
      const int nonzero = (s1 > 0.0) + (s2 > 0.0) + (s3 > 0.0);
      return nonzero == 3 ? 1 : (nonzero == 2 ? 3 : 4);
    }
  }
  // Class 2: the silhouette is a quadrilateral whose diagonals are two
  // opposite edges (a, b) and (c, d); the thick vertex is their crossing.
  static const int pairs[3][4] = { { 0, 1, 2, 3 }, { 0, 2, 1, 3 }, { 0, 3, 1, 2 } };
  for (const auto& pr : pairs)
  {
    const int a = pr[0], b = pr[1], c = pr[2], d = pr[3];
    const double oc = Orient(q[a], q[b], q[c]), od = Orient(q[a], q[b], q[d]);
    const double oa = Orient(q[c], q[d], q[a]), ob = Orient(q[c], q[d], q[b]);
    if (oc * od < 0.0 && oa * ob < 0.0)
    {
      const double tau = oa / (oa - ob);
      const Vec2 x = { q[a].X + tau * (q[b].X - q[a].X), q[a].Y + tau * (q[b].Y - q[a].Y) };
      // Silhouette a, c, b, d; triangle (x, u, w) lies over the two faces
      // that contain the edge (u, w): those opposite the other two vertices.
      RasterTriangle(ctx, ts, x, q[a], q[c], b, d, x0, y0, x1, y1, st);
      RasterTriangle(ctx, ts, x, q[c], q[b], a, d, x0, y0, x1, y1, st);
      RasterTriangle(ctx, ts, x, q[b], q[d], a, c, x0, y0, x1, y1, st);
      RasterTriangle(ctx, ts, x, q[d], q[a], b, c, x0, y0, x1, y1, st);
      return 2;
    }
  }
  return 0;  // all four projections collinear: no area
}

struct TileWorker
{
  const TileContext& Ctx;
  vtkSMPThreadLocal<ThreadStats>& Stats;
  void operator()(vtkIdType begin, vtkIdType end)
  {
    ThreadStats& st = this->Stats.Local();
    TetSetup ts;
    for (vtkIdType tile = begin; tile < end; ++tile)
    {
      const int tx = static_cast<int>(tile % this->Ctx.TilesX);
      const int ty = static_cast<int>(tile / this->Ctx.TilesX);
      const int x0 = tx * this->Ctx.TileSize, y0 = ty * this->Ctx.TileSize;
      const int x1 = std::min(this->Ctx.Width, x0 + this->Ctx.TileSize) - 1;
      const int y1 = std::min(this->Ctx.Height, y0 + this->Ctx.TileSize) - 1;
      for (int32_t item = this->Ctx.TileStart[tile]; item < this->Ctx.TileStart[tile + 1]; ++item)
      {
        const int32_t tet = this->Ctx.TileItems[item];
        const int32_t* range = &this->Ctx.TileRange[4 * tet];
        // Pixel rectangle of the tetrahedron within this tile.
        SetupTet(*this->Ctx.Mesh, tet, *this->Ctx.Frame, ts);
        const bool first = range[0] == tx && range[1] == ty;
        if (this->Ctx.Clipped[tet])
        {
          RasterClipped(this->Ctx, ts, x0, y0, x1, y1, st);
          if (first)
          {
            ++st.ClassCounts[0];
          }
          continue;
        }
        const int cls = ProjectAndRaster(this->Ctx, tet, ts, x0, y0, x1, y1, st);
        if (first)
        {
          static const int trianglesOfClass[5] = { 0, 3, 4, 2, 1 };
          ++st.ClassCounts[cls];
          st.Triangles += trianglesOfClass[cls];
        }
      }
    }
    st.Batch.Flush(*this->Ctx.TF, this->Ctx.RGBA);
  }
};

bool Unproject(const vtkMatrix4x4* inv, double x, double y, double z, double out[3])
{
  const double in[4] = { x, y, z, 1.0 };
  double h[4];
  const_cast<vtkMatrix4x4*>(inv)->MultiplyPoint(in, h);
  if (h[3] == 0.0)
  {
    return false;
  }
  for (int d = 0; d < 3; ++d)
  {
    out[d] = h[d] / h[3];
  }
  return true;
}
}

void ProjectedTetrahedraRasterizer::FindRayConstraints(
  const PreparedMesh& mesh, const void* frame, int width, int height)
{
  // Every boundary face (no neighbour) is scan-converted; at each pixel it
  // covers, the ray meets it at t, entering or leaving the mesh.  Sorted
  // by (pixel, t), a face left followed by a face entered is a gap in the
  // mesh along that ray: the cell left must come before the cell entered.
  const RayFrame& rf = *static_cast<const RayFrame*>(frame);
  const std::vector<int32_t>& nb = mesh.Neighbors();
  struct Hit
  {
    int32_t Pixel;
    float T;
    int32_t Tet;  // >= 0 entering, -(tet + 1) leaving
    bool operator<(const Hit& o) const { return Pixel < o.Pixel || (Pixel == o.Pixel && T < o.T); }
  };
  vtkSMPThreadLocal<std::vector<Hit>> local;
  vtkSMPTools::For(0, mesh.NumberOfTets, [&](vtkIdType begin, vtkIdType end) {
    std::vector<Hit>& hits = local.Local();
    for (vtkIdType t = begin; t < end; ++t)
    {
      const int32_t* v = &mesh.Tets[4 * t];
      for (int k = 0; k < 4; ++k)
      {
        if (nb[4 * t + k] >= 0)
        {
          continue;
        }
        const int32_t f[3] = { v[(k + 1) % 4], v[(k + 2) % 4], v[(k + 3) % 4] };
        if (this->NearClip[f[0]] < 0.0f || this->NearClip[f[1]] < 0.0f || this->NearClip[f[2]] < 0.0f)
        {
          continue;  // crosses the near plane: no reliable projection
        }
        Vec2 q[3];
        for (int m = 0; m < 3; ++m)
        {
          q[m] = { this->Screen[2 * f[m]], this->Screen[2 * f[m] + 1] };
        }
        double area = Orient(q[0], q[1], q[2]);
        if (area == 0.0)
        {
          continue;
        }
        Affine num, den;
        FacePlane(&mesh.Points[3 * f[0]], &mesh.Points[3 * f[1]], &mesh.Points[3 * f[2]],
          &mesh.Points[3 * v[k]], rf, num, den);
        if (area < 0.0)
        {
          std::swap(q[1], q[2]);
        }
        const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({ q[0].X, q[1].X, q[2].X }))));
        const int x1 = std::min(width - 1, static_cast<int>(std::floor(std::max({ q[0].X, q[1].X, q[2].X }))));
        const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({ q[0].Y, q[1].Y, q[2].Y }))));
        const int y1 = std::min(height - 1, static_cast<int>(std::floor(std::max({ q[0].Y, q[1].Y, q[2].Y }))));
        for (int j = y0; j <= y1; ++j)
        {
          for (int i = x0; i <= x1; ++i)
          {
            const Vec2 p = { static_cast<double>(i), static_cast<double>(j) };
            if (Orient(q[0], q[1], p) < 0.0 || Orient(q[1], q[2], p) < 0.0 || Orient(q[2], q[0], p) < 0.0)
            {
              continue;
            }
            const double dn = den(i, j);
            if (dn == 0.0)
            {
              continue;
            }
            const double tt = num(i, j) / dn;
            if (tt < 0.0 || tt > 1.0)
            {
              continue;
            }
            const int32_t tet = static_cast<int32_t>(t);
            hits.push_back({ j * width + i, static_cast<float>(tt), dn < 0.0 ? tet : -(tet + 1) });
          }
        }
      }
    }
  });
  std::vector<Hit> hits;
  for (auto& h : local)
  {
    hits.insert(hits.end(), h.begin(), h.end());
  }
  vtkSMPTools::Sort(hits.begin(), hits.end());
  this->Constraints.clear();
  for (size_t i = 0; i < hits.size();)
  {
    size_t j = i;
    int32_t left = -1;
    for (; j < hits.size() && hits[j].Pixel == hits[i].Pixel; ++j)
    {
      if (hits[j].Tet < 0)
      {
        left = -(hits[j].Tet + 1);
      }
      else
      {
        if (left >= 0 && left != hits[j].Tet)
        {
          this->Constraints.emplace_back(left, hits[j].Tet);
        }
        left = -1;
      }
    }
    i = j;
  }
  vtkSMPTools::Sort(this->Constraints.begin(), this->Constraints.end());
  this->Constraints.erase(
    std::unique(this->Constraints.begin(), this->Constraints.end()), this->Constraints.end());
}

bool ProjectedTetrahedraRasterizer::Render(const PreparedMesh& mesh, const TransferFunction& tf,
  vtkTetFlowVisibilitySort* sort, vtkCamera* camera, vtkMatrix4x4* modelToWorld, int width,
  int height, const float* depth, float* rgba, FrameStatistics& stats, std::string& error,
  const double* clipBox)
{
  const double start = Now();
  stats = FrameStatistics();
  stats.Tetrahedra = mesh.NumberOfTets;
  if (width <= 0 || height <= 0 || !camera || !sort)
  {
    error = "invalid image size, camera or sort";
    return false;
  }
  stats.SortName = sort->GetClassName();
  const size_t npix = static_cast<size_t>(width) * height;
  std::fill(rgba, rgba + 4 * npix, 0.0f);
  if (mesh.NumberOfTets == 0 || tf.IsTransparent())
  {
    stats.TotalSeconds = Now() - start;
    return true;
  }

  // World (or model) to normalized device coordinates, and back.
  vtkNew<vtkMatrix4x4> m;
  m->DeepCopy(camera->GetCompositeProjectionTransformMatrix(
    static_cast<double>(width) / height, -1.0, 1.0));
  if (modelToWorld)
  {
    vtkMatrix4x4::Multiply4x4(m, modelToWorld, m);
  }
  vtkNew<vtkMatrix4x4> inv;
  vtkMatrix4x4::Invert(m, inv);

  // Rays at pixel centres: NDC x = (2i + 1)/W - 1.
  RayFrame rf;
  rf.Parallel = camera->GetParallelProjection() != 0;
  {
    auto ndcX = [&](double i) { return (2.0 * i + 1.0) / width - 1.0; };
    auto ndcY = [&](double j) { return (2.0 * j + 1.0) / height - 1.0; };
    double n00[3], n10[3], n01[3], f00[3], f10[3], f01[3];
    if (!Unproject(inv, ndcX(0), ndcY(0), -1, n00) || !Unproject(inv, ndcX(1), ndcY(0), -1, n10) ||
      !Unproject(inv, ndcX(0), ndcY(1), -1, n01) || !Unproject(inv, ndcX(0), ndcY(0), 1, f00) ||
      !Unproject(inv, ndcX(1), ndcY(0), 1, f10) || !Unproject(inv, ndcX(0), ndcY(1), 1, f01))
    {
      error = "the camera's projection cannot be inverted";
      return false;
    }
    for (int d = 0; d < 3; ++d)
    {
      rf.O[d][0] = n00[d];
      rf.O[d][1] = n10[d] - n00[d];
      rf.O[d][2] = n01[d] - n00[d];
      rf.D[d][0] = f00[d] - n00[d];
      rf.D[d][1] = (f10[d] - n10[d]) - rf.D[d][0];
      rf.D[d][2] = (f01[d] - n01[d]) - rf.D[d][0];
    }
  }
  this->RayLength.resize(npix);
  vtkSMPTools::For(0, height, [&](vtkIdType jb, vtkIdType je) {
    for (vtkIdType j = jb; j < je; ++j)
    {
      for (int i = 0; i < width; ++i)
      {
        double s = 0.0;
        for (int d = 0; d < 3; ++d)
        {
          const double c = rf.D[d][0] + rf.D[d][1] * i + rf.D[d][2] * j;
          s += c * c;
        }
        this->RayLength[j * width + i] = static_cast<float>(std::sqrt(s));
      }
    }
  });
  const float* maxT = nullptr;
  if (depth)
  {
    // t along the ray of the opaque surface at window depth z in [0, 1].
    this->MaxT.resize(npix);
    vtkSMPTools::For(0, height, [&](vtkIdType jb, vtkIdType je) {
      for (vtkIdType j = jb; j < je; ++j)
      {
        for (int i = 0; i < width; ++i)
        {
          const size_t pix = j * width + i;
          const double z = depth[pix];
          if (!(z < 1.0))
          {
            this->MaxT[pix] = 1.0f;
            continue;
          }
          double p[3];
          Unproject(inv, (2.0 * i + 1.0) / width - 1.0, (2.0 * j + 1.0) / height - 1.0,
            2.0 * z - 1.0, p);
          double num = 0.0, den = 0.0;
          for (int d = 0; d < 3; ++d)
          {
            const double o = rf.O[d][0] + rf.O[d][1] * i + rf.O[d][2] * j;
            const double dd = rf.D[d][0] + rf.D[d][1] * i + rf.D[d][2] * j;
            num += (p[d] - o) * dd;
            den += dd * dd;
          }
          this->MaxT[pix] = static_cast<float>(std::max(0.0, num / den));
        }
      }
    });
    maxT = this->MaxT.data();
  }

  const float* minT = nullptr;
  if (clipBox)
  {
    // The ray's parameter interval inside the box, per pixel (slab test);
    // both boards on either side of a cut compute the same t for it.
    if (!maxT)
    {
      this->MaxT.assign(npix, 1.0f);
      maxT = this->MaxT.data();
    }
    this->MinT.resize(npix);
    vtkSMPTools::For(0, height, [&](vtkIdType jb, vtkIdType je) {
      for (vtkIdType j = jb; j < je; ++j)
      {
        for (int i = 0; i < width; ++i)
        {
          double lo = 0.0, hi = this->MaxT[j * width + i];
          for (int d = 0; d < 3 && lo <= hi; ++d)
          {
            const double o = rf.O[d][0] + rf.O[d][1] * i + rf.O[d][2] * j;
            const double dd = rf.D[d][0] + rf.D[d][1] * i + rf.D[d][2] * j;
            if (dd != 0.0)
            {
              double a = (clipBox[2 * d] - o) / dd, b = (clipBox[2 * d + 1] - o) / dd;
              if (a > b)
              {
                std::swap(a, b);
              }
              lo = std::max(lo, a);
              hi = std::min(hi, b);
            }
            else if (o < clipBox[2 * d] || o >= clipBox[2 * d + 1])
            {
              hi = -1.0;  // parallel to the slab and outside it
            }
          }
          this->MinT[j * width + i] = static_cast<float>(lo);
          this->MaxT[j * width + i] = static_cast<float>(hi > lo ? hi : lo);
        }
      }
    });
    minT = this->MinT.data();
  }

  // Project the points.
  double t0 = Now();
  const vtkIdType np = mesh.NumberOfPoints;
  this->Screen.resize(2 * np);
  this->NearClip.resize(np);
  this->FarClip.resize(np);
  double mm[16];
  vtkMatrix4x4::DeepCopy(mm, m);
  vtkSMPTools::For(0, np, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = b; i < e; ++i)
    {
      const double* p = &mesh.Points[3 * i];
      double c[4];
      for (int r = 0; r < 4; ++r)
      {
        c[r] = mm[4 * r] * p[0] + mm[4 * r + 1] * p[1] + mm[4 * r + 2] * p[2] + mm[4 * r + 3];
      }
      this->NearClip[i] = static_cast<float>(c[2] + c[3]);
      this->FarClip[i] = static_cast<float>(c[3] - c[2]);
      if (c[3] > 0.0)
      {
        this->Screen[2 * i] = ((c[0] / c[3] + 1.0) * width - 1.0) * 0.5;
        this->Screen[2 * i + 1] = ((c[1] / c[3] + 1.0) * height - 1.0) * 0.5;
      }
      else
      {
        this->Screen[2 * i] = this->Screen[2 * i + 1] = 0.0;
      }
    }
  });
  stats.ProjectSeconds = Now() - t0;
  if (this->Progress)
  {
    this->Progress(0.1);
  }

  // Step II: visibility sort.
  t0 = Now();
  const ViewPoint view = vtkTetFlowVisibilitySort::MakeViewPoint(camera, modelToWorld);
  if (sort->UsesRayConstraints())
  {
    this->FindRayConstraints(mesh, &rf, width, height);
    sort->SetRayConstraints(&this->Constraints);
  }
  sort->ComputeOrder(mesh, view, this->Order);
  sort->SetRayConstraints(nullptr);
  stats.RayConstraints = static_cast<vtkIdType>(this->Constraints.size());
  stats.CycleBreaks = sort->GetNumberOfCycleBreaks();
  stats.SortSeconds = Now() - t0;
  if (this->Progress)
  {
    this->Progress(0.3);
  }

  // Bin the order into tiles.
  t0 = Now();
  const int ts = std::max(4, this->TileSize);
  const int tilesX = (width + ts - 1) / ts, tilesY = (height + ts - 1) / ts;
  const vtkIdType nt = mesh.NumberOfTets;
  this->TileRange.resize(4 * nt);
  this->Clipped.resize(nt);
  vtkSMPTools::For(0, nt, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType t = b; t < e; ++t)
    {
      const int32_t* v = &mesh.Tets[4 * t];
      int32_t* range = &this->TileRange[4 * t];
      range[0] = -1;
      int behindNear = 0, beyondFar = 0;
      for (int k = 0; k < 4; ++k)
      {
        behindNear += this->NearClip[v[k]] < 0.0f;
        beyondFar += this->FarClip[v[k]] < 0.0f;
      }
      if (behindNear == 4 || beyondFar == 4)
      {
        continue;
      }
      double lo[2] = { 1e300, 1e300 }, hi[2] = { -1e300, -1e300 };
      auto add = [&](double x, double y) {
        lo[0] = std::min(lo[0], x);
        lo[1] = std::min(lo[1], y);
        hi[0] = std::max(hi[0], x);
        hi[1] = std::max(hi[1], y);
      };
      this->Clipped[t] = behindNear > 0;
      if (behindNear == 0)
      {
        for (int k = 0; k < 4; ++k)
        {
          add(this->Screen[2 * v[k]], this->Screen[2 * v[k] + 1]);
        }
      }
      else
      {
        // The part of the tetrahedron in front of the near plane is the
        // convex hull of its front vertices and of its edges' crossings.
        double clip[4][4];
        for (int k = 0; k < 4; ++k)
        {
          const double* p = &mesh.Points[3 * v[k]];
          for (int r = 0; r < 4; ++r)
          {
            clip[k][r] = mm[4 * r] * p[0] + mm[4 * r + 1] * p[1] + mm[4 * r + 2] * p[2] + mm[4 * r + 3];
          }
        }
        auto addClip = [&](const double c[4]) {
          add(((c[0] / c[3] + 1.0) * width - 1.0) * 0.5, ((c[1] / c[3] + 1.0) * height - 1.0) * 0.5);
        };
        for (int a = 0; a < 4; ++a)
        {
          const double ca = clip[a][2] + clip[a][3];
          if (ca >= 0.0)
          {
            addClip(clip[a]);
          }
          for (int bb = a + 1; bb < 4; ++bb)
          {
            const double cb = clip[bb][2] + clip[bb][3];
            if ((ca < 0.0) != (cb < 0.0))
            {
              const double w = ca / (ca - cb);
              double c[4];
              for (int r = 0; r < 4; ++r)
              {
                c[r] = clip[a][r] + w * (clip[bb][r] - clip[a][r]);
              }
              c[3] = std::max(c[3], 1e-300);
              addClip(c);
            }
          }
        }
        // One pixel of slack for rounding in the crossing points.
        lo[0] -= 1.0;
        lo[1] -= 1.0;
        hi[0] += 1.0;
        hi[1] += 1.0;
      }
      const double x0 = std::ceil(lo[0]), y0 = std::ceil(lo[1]);
      const double x1 = std::floor(hi[0]), y1 = std::floor(hi[1]);
      if (x0 > x1 || y0 > y1 || x1 < 0 || y1 < 0 || x0 > width - 1 || y0 > height - 1)
      {
        continue;
      }
      range[0] = static_cast<int32_t>(std::max(0.0, x0)) / ts;
      range[1] = static_cast<int32_t>(std::max(0.0, y0)) / ts;
      range[2] = static_cast<int32_t>(std::min<double>(width - 1, x1)) / ts;
      range[3] = static_cast<int32_t>(std::min<double>(height - 1, y1)) / ts;
    }
  });
  const int ntiles = tilesX * tilesY;
  this->TileStart.assign(ntiles + 1, 0);
  vtkIdType rendered = 0;
  for (const int32_t t : this->Order)
  {
    const int32_t* r = &this->TileRange[4 * t];
    if (r[0] < 0)
    {
      continue;
    }
    ++rendered;
    for (int y = r[1]; y <= r[3]; ++y)
    {
      for (int x = r[0]; x <= r[2]; ++x)
      {
        ++this->TileStart[y * tilesX + x + 1];
      }
    }
  }
  for (int i = 0; i < ntiles; ++i)
  {
    this->TileStart[i + 1] += this->TileStart[i];
  }
  if (this->TileStart[ntiles] > std::numeric_limits<int32_t>::max() - 1)
  {
    error = "too many tile entries";
    return false;
  }
  this->TileItems.resize(this->TileStart[ntiles]);
  {
    std::vector<int32_t> fill(this->TileStart.begin(), this->TileStart.end() - 1);
    for (const int32_t t : this->Order)
    {
      const int32_t* r = &this->TileRange[4 * t];
      if (r[0] < 0)
      {
        continue;
      }
      for (int y = r[1]; y <= r[3]; ++y)
      {
        for (int x = r[0]; x <= r[2]; ++x)
        {
          this->TileItems[fill[y * tilesX + x]++] = t;
        }
      }
    }
  }
  stats.RenderedTetrahedra = rendered;
  stats.BinSeconds = Now() - t0;
  if (this->Progress)
  {
    this->Progress(0.4);
  }

  // Steps III-VI, tiles in parallel.
  t0 = Now();
  TileContext ctx;
  ctx.Mesh = &mesh;
  ctx.TF = &tf;
  ctx.Frame = &rf;
  ctx.Screen = this->Screen.data();
  ctx.TileRange = this->TileRange.data();
  ctx.Clipped = this->Clipped.data();
  ctx.TileStart = this->TileStart.data();
  ctx.TileItems = this->TileItems.data();
  ctx.RayLength = this->RayLength.data();
  ctx.MinT = minT;
  ctx.MaxT = maxT;
  ctx.RGBA = rgba;
  ctx.Width = width;
  ctx.Height = height;
  ctx.TileSize = ts;
  ctx.TilesX = tilesX;
  vtkSMPThreadLocal<ThreadStats> local;
  TileWorker worker{ ctx, local };
  vtkSMPTools::For(0, ntiles, 1, worker);
  for (const ThreadStats& s : local)
  {
    for (int c = 0; c < 5; ++c)
    {
      stats.ClassCounts[c] += s.ClassCounts[c];
    }
    stats.Triangles += s.Triangles;
    stats.Fragments += s.Fragments;
  }
  stats.RasterSeconds = Now() - t0;
  stats.TotalSeconds = Now() - start;
  if (this->Progress)
  {
    this->Progress(1.0);
  }
  return true;
}

}
