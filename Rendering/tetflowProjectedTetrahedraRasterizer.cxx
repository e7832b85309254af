#include "tetflowProjectedTetrahedraRasterizer.h"
#include "tetflowFragmentBatch.h"
#include "tetflowPreparedMesh.h"
#include "tetflowScanConversion.h"
#include "tetflowScanSetup.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

namespace tetflow
{
// A thread's share of steps III-VI.
struct RasterThread
{
  vtkIdType Fragments = 0;
  FragmentBatch Batch;  // this thread's fragments not yet integrated
  ScanScratch Scratch;
};

// The tile workers' threads, kept between frames: their batches and scan
// scratch are allocated once, not every frame.
struct TileThreads
{
  vtkSMPThreadLocal<RasterThread> Local;
};

ProjectedTetrahedraRasterizer::ProjectedTetrahedraRasterizer() = default;
ProjectedTetrahedraRasterizer::~ProjectedTetrahedraRasterizer() = default;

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


// The Shirley-Tuchman classes of the tetrahedra drawn (statistics).
struct ClassTally
{
  vtkIdType ClassCounts[5] = { 0, 0, 0, 0, 0 };  // [0] clipped at the near plane
  vtkIdType Triangles = 0;
};

struct TileContext
{
  const PreparedMesh* Mesh;
  const float* Gradients;  // 3 per tet
  const RayFrame* Frame;
  const double* Screen;
  const int16_t* PixelBox;
  const uint8_t* Clipped;
  const int32_t* TileStart;
  const int32_t* TileFrom;  // per tile, its first item not rasterized yet
  const int32_t* TileItems;
  ScanTarget Target;
  int Width, Height, TileSize, TilesX;
};

// Shirley-Tuchman classification (steps III-IV) of the projections q of the
// four vertices, from the signed areas of the four faces' projections,
// oriented alike (as the faces of a closed surface, they sum to zero):
// three of one sign and one of the other, a vertex projects inside the
// triangle of the other three (class 1: 3 triangles fan from it); two and
// two, the silhouette is a quadrilateral whose diagonals cross (class 2: 4
// triangles); one face edge-on, a vertex projects onto an edge (class 3: 2
// triangles); two, onto a vertex (class 4: 1 triangle); 0 when the
// projection has no area.  The scan conversion itself needs no triangles
// (tetflowScanConversion.h): it covers the same pixels, the union of the
// triangles, and integrates what their thick-vertex interpolation
// approximates; the classes and triangle counts are the frame's statistics
// and the performance model's input.
int ClassOfFaceAreas(const double area[4])
{
  int positive = 0, negative = 0;
  for (int f = 0; f < 4; ++f)
  {
    positive += area[f] > 0.0;
    negative += area[f] < 0.0;
  }
  if (positive == 0 || negative == 0)
  {
    return 0;
  }
  switch (4 - positive - negative)
  {
    case 0:
      return positive == 2 ? 2 : 1;
    case 1:
      return 3;
    default:
      return 4;
  }
}

int ProjectionClass(const Vec2 q[4])
{
  const double area[4] = { Orient(q[1], q[2], q[3]), -Orient(q[0], q[2], q[3]), Orient(q[0], q[1], q[3]),
    -Orient(q[0], q[1], q[2]) };
  return ClassOfFaceAreas(area);
}

#ifdef TETFLOW_AVX2_PATH
// Orient of vertices a, b, c, four tetrahedra at once (x[k], y[k]: vertex
// k's projection in each lane), with Orient's operations.
TETFLOW_AVX2 inline __m256d Orient4(const __m256d* x, const __m256d* y, int a, int b, int c)
{
  return _mm256_sub_pd(_mm256_mul_pd(_mm256_sub_pd(x[b], x[a]), _mm256_sub_pd(y[c], y[a])),
    _mm256_mul_pd(_mm256_sub_pd(y[b], y[a]), _mm256_sub_pd(x[c], x[a])));
}

// The pixel boxes and classes of four tetrahedra (tets[0..3]) none of whose
// vertices lies behind the near plane, lane by lane the operations of the
// scalar loop (pixelBoxes in Render): the same boxes and classes.  Returns
// false, having written nothing, if a vertex lies behind the near plane or
// its projection is NaN (overflowed view arithmetic, where the scalar
// loop's min and max skip it and the vector ones would not).
TETFLOW_AVX2 bool PixelBoxesFour(const int32_t* tets, const double* screen, const float* nearClip,
  const float* farClip, int width, int height, int16_t* boxes, uint8_t* clipped, int classOf[4])
{
  __m256d x[4], y[4];
  __m128i beyondFar = _mm_setzero_si128();
  const __m128 zero = _mm_setzero_ps();
  for (int k = 0; k < 4; ++k)
  {
    const __m128i v = _mm_setr_epi32(tets[k], tets[4 + k], tets[8 + k], tets[12 + k]);
    if (_mm_movemask_ps(_mm_cmplt_ps(_mm_i32gather_ps(nearClip, v, 4), zero)))
    {
      return false;
    }
    beyondFar = _mm_sub_epi32(beyondFar, _mm_castps_si128(_mm_cmplt_ps(_mm_i32gather_ps(farClip, v, 4), zero)));
    const __m128i twice = _mm_add_epi32(v, v);
    x[k] = _mm256_i32gather_pd(screen, twice, 8);
    y[k] = _mm256_i32gather_pd(screen + 1, twice, 8);
    if (_mm256_movemask_pd(_mm256_cmp_pd(x[k], y[k], _CMP_UNORD_Q)))
    {
      return false;
    }
  }
  const __m256d lx = _mm256_min_pd(_mm256_min_pd(x[0], x[1]), _mm256_min_pd(x[2], x[3]));
  const __m256d ly = _mm256_min_pd(_mm256_min_pd(y[0], y[1]), _mm256_min_pd(y[2], y[3]));
  const __m256d hx = _mm256_max_pd(_mm256_max_pd(x[0], x[1]), _mm256_max_pd(x[2], x[3]));
  const __m256d hy = _mm256_max_pd(_mm256_max_pd(y[0], y[1]), _mm256_max_pd(y[2], y[3]));
  const __m256d x0 = _mm256_ceil_pd(lx), y0 = _mm256_ceil_pd(ly);
  const __m256d x1 = _mm256_floor_pd(hx), y1 = _mm256_floor_pd(hy);
  const __m256d zeroD = _mm256_setzero_pd();
  const __m256d right = _mm256_set1_pd(width - 1), top = _mm256_set1_pd(height - 1);
  const __m256d empty = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(x0, x1, _CMP_GT_OQ), _mm256_cmp_pd(y0, y1, _CMP_GT_OQ)),
    _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(x1, zeroD, _CMP_LT_OQ), _mm256_cmp_pd(y1, zeroD, _CMP_LT_OQ)),
      _mm256_or_pd(_mm256_cmp_pd(x0, right, _CMP_GT_OQ), _mm256_cmp_pd(y0, top, _CMP_GT_OQ))));
  alignas(16) int32_t bx0[4], by0[4], bx1[4], by1[4], far[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(bx0), _mm256_cvttpd_epi32(_mm256_max_pd(zeroD, x0)));
  _mm_store_si128(reinterpret_cast<__m128i*>(by0), _mm256_cvttpd_epi32(_mm256_max_pd(zeroD, y0)));
  _mm_store_si128(reinterpret_cast<__m128i*>(bx1), _mm256_cvttpd_epi32(_mm256_min_pd(right, x1)));
  _mm_store_si128(reinterpret_cast<__m128i*>(by1), _mm256_cvttpd_epi32(_mm256_min_pd(top, y1)));
  _mm_store_si128(reinterpret_cast<__m128i*>(far), beyondFar);
  // The four faces' projected areas, as ProjectionClass computes them.
  const __m256d minus = _mm256_set1_pd(-0.0);
  alignas(32) double area[4][4];
  _mm256_store_pd(area[0], Orient4(x, y, 1, 2, 3));
  _mm256_store_pd(area[1], _mm256_xor_pd(Orient4(x, y, 0, 2, 3), minus));
  _mm256_store_pd(area[2], Orient4(x, y, 0, 1, 3));
  _mm256_store_pd(area[3], _mm256_xor_pd(Orient4(x, y, 0, 1, 2), minus));
  const int emptyLanes = _mm256_movemask_pd(empty);
  for (int lane = 0; lane < 4; ++lane)
  {
    int16_t* box = boxes + 4 * lane;
    box[0] = -1;
    classOf[lane] = -1;
    if (far[lane] == 4)
    {
      continue;
    }
    clipped[lane] = 0;
    if (emptyLanes & (1 << lane))
    {
      continue;
    }
    box[0] = static_cast<int16_t>(bx0[lane]);
    box[1] = static_cast<int16_t>(by0[lane]);
    box[2] = static_cast<int16_t>(bx1[lane]);
    box[3] = static_cast<int16_t>(by1[lane]);
    const double a[4] = { area[0][lane], area[1][lane], area[2][lane], area[3][lane] };
    classOf[lane] = ClassOfFaceAreas(a);
  }
  return true;
}
#endif

// An item of a tile: a tetrahedron and its pixel rectangle within the tile.
struct ItemSetup
{
  int32_t Tet;
  int X0, Y0, X1, Y1;
};

// The inputs of up to four items, lane by lane: vertices, the scalar at
// the first, its gradient, the rectangle's corner and middle.
struct LaneInputs
{
  double P[4][3][4], S0[4], G[3][4], X0[4], Y0[4], IC[4], JC[4];
};

void GatherInputs(const TileContext& ctx, const ItemSetup* items, int lanes, LaneInputs& in)
{
  for (int lane = 0; lane < lanes; ++lane)
  {
    const ItemSetup& it = items[lane];
    const int32_t* v = &ctx.Mesh->Tets[4 * it.Tet];
    for (int k = 0; k < 4; ++k)
    {
      for (int d = 0; d < 3; ++d)
      {
        in.P[k][d][lane] = ctx.Mesh->Points[3 * v[k] + d];
      }
    }
    in.S0[lane] = ctx.Mesh->CellScalars ? ctx.Mesh->Scalars[it.Tet] : ctx.Mesh->Scalars[v[0]];
    for (int d = 0; d < 3; ++d)
    {
      in.G[d][lane] = ctx.Gradients[3 * it.Tet + d];
    }
    in.X0[lane] = it.X0;
    in.Y0[lane] = it.Y0;
    in.IC[lane] = 0.5 * (it.X0 + it.X1);
    in.JC[lane] = 0.5 * (it.Y0 + it.Y1);
  }
}

// The plane values of a tetrahedron, in one order for the set-up that
// writes them (ScanPlanes, per lane) and the scan conversion that reads
// them (ScanSetup): Num[4][3], Den[4][3], S[3], T[3], TRef; value k of
// lane l sits at planes[k * lanes + l].
constexpr int PlaneValues = 31;

template <typename Planes, typename Visit>
TETFLOW_ALWAYS_INLINE void ForEachPlaneValue(Planes& p, Visit visit)
{
  int k = 0;
  for (int m = 0; m < 4; ++m)
  {
    for (int c = 0; c < 3; ++c)
    {
      visit(k++, p.Num[m][c]);
    }
  }
  for (int m = 0; m < 4; ++m)
  {
    for (int c = 0; c < 3; ++c)
    {
      visit(k++, p.Den[m][c]);
    }
  }
  for (int c = 0; c < 3; ++c)
  {
    visit(k++, p.S[c]);
  }
  for (int c = 0; c < 3; ++c)
  {
    visit(k++, p.T[c]);
  }
  visit(k, p.TRef);
}

// Returns bit 0: valid; bit 1: to be scanned in double.
int SetupOne(const TileContext& ctx, const ItemSetup& item, double* planes)
{
  LaneInputs in;
  GatherInputs(ctx, &item, 1, in);
  double p[4][3], g[3];
  for (int k = 0; k < 4; ++k)
  {
    for (int d = 0; d < 3; ++d)
    {
      p[k][d] = in.P[k][d][0];
    }
  }
  for (int d = 0; d < 3; ++d)
  {
    g[d] = in.G[d][0];
  }
  ScanPlanes<double> out;
  const bool valid = ComputeScanPlanes<double>(
    *ctx.Frame, p, in.S0[0], g, in.X0[0], in.Y0[0], in.IC[0], in.JC[0], out);
  ForEachPlaneValue(out, [planes](int k, double x) { planes[k] = x; });
  return (valid ? 1 : 0) | (out.Exact ? 2 : 0);
}

#ifdef TETFLOW_AVX2_PATH
// Four items at once; returns the mask of the valid lanes, and (<< 4) of
// those to be scanned in double.
TETFLOW_AVX2 int SetupFour(const TileContext& ctx, const ItemSetup* items, double* planes)
{
  LaneInputs in;
  GatherInputs(ctx, items, 4, in);
  Lanes4 p[4][3], g[3];
  for (int k = 0; k < 4; ++k)
  {
    for (int d = 0; d < 3; ++d)
    {
      p[k][d] = _mm256_loadu_pd(in.P[k][d]);
    }
  }
  for (int d = 0; d < 3; ++d)
  {
    g[d] = _mm256_loadu_pd(in.G[d]);
  }
  ScanPlanes<Lanes4> out;
  const Lanes4 valid = ComputeScanPlanes<Lanes4>(*ctx.Frame, p, _mm256_loadu_pd(in.S0), g,
    _mm256_loadu_pd(in.X0), _mm256_loadu_pd(in.Y0), _mm256_loadu_pd(in.IC), _mm256_loadu_pd(in.JC), out);
  ForEachPlaneValue(out, [planes](int k, Lanes4 x) TETFLOW_AVX2 { _mm256_storeu_pd(planes + 4 * k, x.V); });
  return _mm256_movemask_pd(valid.V) | (_mm256_movemask_pd(out.Exact.V) << 4);
}
#endif

// Steps III-VI for the items [first, last) of a tile, in order, into the
// thread's batch (not flushed: the caller flushes before another thread
// may take the tile).
void RasterTileItems(const TileContext& ctx, RasterThread& st, vtkIdType tile, int32_t first, int32_t last)
{
  const bool vector = UsesAVX2();
  const int tx = static_cast<int>(tile % ctx.TilesX);
  const int ty = static_cast<int>(tile / ctx.TilesX);
  const int x0 = tx * ctx.TileSize, y0 = ty * ctx.TileSize;
  const int x1 = std::min(ctx.Width, x0 + ctx.TileSize) - 1;
  const int y1 = std::min(ctx.Height, y0 + ctx.TileSize) - 1;
  // Four items at a time: their set-ups together (in AVX2), then each
  // scan-converted in the tile's order.
  for (int32_t item = first; item < last; item += 4)
  {
    // The items are in visibility order, scattered over the mesh's
    // arrays: fetch ahead, the connectivity, box and gradient first,
    // then the vertices and the scalar the set-up reads.
    for (int32_t ahead = item + 16; ahead < std::min(last, item + 20); ++ahead)
    {
      const int32_t t = ctx.TileItems[ahead];
      __builtin_prefetch(&ctx.Mesh->Tets[4 * t]);
      __builtin_prefetch(&ctx.PixelBox[4 * t]);
      __builtin_prefetch(&ctx.Gradients[3 * t]);
      __builtin_prefetch(&ctx.Clipped[t]);
    }
    for (int32_t ahead = item + 8; ahead < std::min(last, item + 12); ++ahead)
    {
      const int32_t* w = &ctx.Mesh->Tets[4 * ctx.TileItems[ahead]];
      for (int k = 0; k < 4; ++k)
      {
        __builtin_prefetch(&ctx.Mesh->Points[3 * w[k]]);
        __builtin_prefetch(&ctx.Screen[2 * w[k]]);
      }
      __builtin_prefetch(&ctx.Mesh->Scalars[ctx.Mesh->CellScalars ? ctx.TileItems[ahead] : w[0]]);
    }
    const int lanes = std::min<int32_t>(4, last - item);
    ItemSetup items[4];
    for (int lane = 0; lane < 4; ++lane)
    {
      // (A short last group repeats its last item.)
      const int32_t tet = ctx.TileItems[item + std::min(lane, lanes - 1)];
      const int16_t* box = &ctx.PixelBox[4 * tet];
      items[lane] = { tet, std::max<int>(x0, box[0]), std::max<int>(y0, box[1]), std::min<int>(x1, box[2]),
        std::min<int>(y1, box[3]) };
    }
    alignas(32) double planes[4 * PlaneValues];
    int valid = 0, exact = 0, stride = 4;
#ifdef TETFLOW_AVX2_PATH
    if (vector)
    {
      const int bits = SetupFour(ctx, items, planes);
      valid = bits & 15;
      exact = bits >> 4;
    }
    else
#endif
    {
      stride = 1;
      for (int lane = 0; lane < lanes; ++lane)
      {
        const int bits = SetupOne(ctx, items[lane], planes + PlaneValues * lane);
        valid |= (bits & 1) << lane;
        exact |= (bits >> 1) << lane;
      }
    }
    for (int lane = 0; lane < lanes; ++lane)
    {
      const ItemSetup& it = items[lane];
      const int32_t* v = &ctx.Mesh->Tets[4 * it.Tet];
      const bool clipped = ctx.Clipped[it.Tet] != 0;
      if (valid & (1 << lane))
      {
        // Steps III-VI over the tetrahedron's pixels within this tile.
        ScanSetup scan;
        const double* mine = stride == 4 ? planes + lane : planes + PlaneValues * lane;
        ForEachPlaneValue(scan, [mine, stride](int k, float& x) { x = static_cast<float>(mine[k * stride]); });
        scan.X0 = it.X0;
        scan.Y0 = it.Y0;
        scan.X1 = it.X1;
        scan.Y1 = it.Y1;
        scan.HasSilhouette = !clipped;
        scan.UseExact = (exact >> lane) & 1;
        if (scan.UseExact)
        {
          ForEachPlaneValue(scan.Exact, [mine, stride](int k, double& x) { x = mine[k * stride]; });
        }
        for (int k = 0; k < 4; ++k)
        {
          scan.Q[k][0] = ctx.Screen[2 * v[k]];
          scan.Q[k][1] = ctx.Screen[2 * v[k] + 1];
          scan.HasSilhouette =
            scan.HasSilhouette && std::abs(scan.Q[k][0]) < 1e9 && std::abs(scan.Q[k][1]) < 1e9;
        }
        st.Fragments += ScanConvert(scan, ctx.Target, st.Scratch, st.Batch);
      }
    }
  }
}

// The tiles' items not rasterized yet (from TileFrom: where the sort's
// serial phase left each tile) to their ends.
struct TileWorker
{
  const TileContext& Ctx;
  vtkSMPThreadLocal<RasterThread>& Stats;
  bool SawOpaque;  // whether the rasterizing during the sort made a pixel opaque
  void operator()(vtkIdType begin, vtkIdType end)
  {
    RasterThread& st = this->Stats.Local();
    st.Batch.SawOpaque = st.Batch.SawOpaque || this->SawOpaque;
    for (vtkIdType tile = begin; tile < end; ++tile)
    {
      RasterTileItems(this->Ctx, st, tile, this->Ctx.TileFrom[tile], this->Ctx.TileStart[tile + 1]);
    }
    st.Batch.Flush(*this->Ctx.Target.TF, this->Ctx.Target.RGBA);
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
  // Faces on the convex hull (found: in a plane of the bounding box) are
  // left out: a ray meets them first or last, so they begin or end no gap
  // (the outer walls of a channel or a box-shaped domain: most hits).
  const RayFrame& rf = *static_cast<const RayFrame*>(frame);
  struct Hit
  {
    int32_t Pixel;
    float T;
    int32_t Tet;  // >= 0 entering, -(tet + 1) leaving
  };
  // (The hits are a frame's own: kept, they would weigh ~15 bytes a
  // tetrahedron on Blunt Fin, past the 200 of issue 7 with the rest, and
  // ~400 on SPX, whose boundary is all gap; keeping them saves ~0.5 ms a
  // frame there.)
  vtkSMPThreadLocal<std::vector<Hit>> local;
  const std::vector<int32_t>& boundary = mesh.GapFaces();
  vtkSMPTools::For(0, static_cast<vtkIdType>(boundary.size()), [&](vtkIdType begin, vtkIdType end) {
    std::vector<Hit>& hits = local.Local();
    for (vtkIdType b = begin; b < end; ++b)
    {
      // The faces are scattered over the mesh's arrays: fetch ahead, the
      // connectivity first, then the vertices' projections and positions.
      if (b + 16 < end)
      {
        __builtin_prefetch(&mesh.Tets[4 * (boundary[b + 16] / 4)]);
      }
      if (b + 8 < end)
      {
        const int32_t* w = &mesh.Tets[4 * (boundary[b + 8] / 4)];
        for (int m = 0; m < 4; ++m)
        {
          __builtin_prefetch(&this->Screen[2 * w[m]]);
          __builtin_prefetch(&this->NearClip[w[m]]);
          __builtin_prefetch(&mesh.Points[3 * w[m]]);
        }
      }
      const int32_t t = boundary[b] / 4, k = boundary[b] % 4;
      const int32_t* v = &mesh.Tets[4 * t];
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
      if (area < 0.0)
      {
        std::swap(q[1], q[2]);
      }
      const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({ q[0].X, q[1].X, q[2].X }))));
      const int x1 = std::min(width - 1, static_cast<int>(std::floor(std::max({ q[0].X, q[1].X, q[2].X }))));
      const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({ q[0].Y, q[1].Y, q[2].Y }))));
      const int y1 = std::min(height - 1, static_cast<int>(std::floor(std::max({ q[0].Y, q[1].Y, q[2].Y }))));
      if (x0 > x1 || y0 > y1)
      {
        continue;  // covers no pixel centre: no plane needed
      }
      double nc[3], dc[3];
      FacePlaneOf<double>(&mesh.Points[3 * f[0]], &mesh.Points[3 * f[1]], &mesh.Points[3 * f[2]],
        &mesh.Points[3 * v[k]], rf, nc, dc);
      const Affine num{ nc[0], nc[1], nc[2] }, den{ dc[0], dc[1], dc[2] };
      for (int j = y0; j <= y1; ++j)
      {
        // The row's span of the triangle (its edges' crossings), one
        // pixel wider each side: the orientation tests decide, the span
        // only spares the pixels surely outside (most of the box of a long
        // thin face, as a boundary seen edge-on has).
        const double y = j;
        double lo = INFINITY, hi = -INFINITY;
        for (int e = 0; e < 3; ++e)
        {
          const Vec2& a = q[e];
          const Vec2& b = q[(e + 1) % 3];
          if (!(y >= std::min(a.Y, b.Y) && y <= std::max(a.Y, b.Y)))
          {
            continue;
          }
          if (a.Y == b.Y)
          {
            lo = std::min(lo, std::min(a.X, b.X));
            hi = std::max(hi, std::max(a.X, b.X));
          }
          else
          {
            const double x = a.X + (y - a.Y) * (b.X - a.X) / (b.Y - a.Y);
            lo = std::min(lo, x);
            hi = std::max(hi, x);
          }
        }
        if (!(lo <= hi))
        {
          continue;
        }
        const int i0 = static_cast<int>(std::min<double>(x1 + 1, std::max<double>(x0, std::floor(lo) - 1.0)));
        const int i1 = static_cast<int>(std::max<double>(x0 - 1, std::min<double>(x1, std::ceil(hi) + 1.0)));
        for (int i = i0; i <= i1; ++i)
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
          hits.push_back({ j * width + i, static_cast<float>(tt), dn < 0.0 ? t : -(t + 1) });
        }
      }
    }
  });
  // Hits by pixel (a counting sort over the pixels from the first hit one
  // to the last): each thread's list counted into a count a pixel of its
  // own (no atomics: two of them a hit cost more than finding the hit), the
  // counts turned into each list's slots at each pixel (lists in order),
  // and each list's hits placed in parallel.  The order within a pixel is
  // then sorted by t and cell, so the result does not depend on the
  // threads.
  std::vector<std::vector<Hit>*> lists;
  size_t total = 0;
  int32_t lowest = INT32_MAX, highest = -1;
  for (auto& h : local)
  {
    lists.push_back(&h);
    total += h.size();
    for (const Hit& hit : h)
    {
      lowest = std::min(lowest, hit.Pixel);
      highest = std::max(highest, hit.Pixel);
    }
  }
  const size_t nlists = lists.size();
  const size_t span = highest >= lowest ? static_cast<size_t>(highest - lowest) + 1 : 0;
  std::vector<int32_t> start(span + 1);  // per pixel, its first hit in sorted
  std::vector<int32_t> slots(nlists * span, 0);  // per list and pixel: its count, then its next slot
  vtkSMPTools::For(0, static_cast<vtkIdType>(nlists), 1, [&](vtkIdType lb, vtkIdType le) {
    for (vtkIdType l = lb; l < le; ++l)
    {
      int32_t* count = slots.data() + l * span;
      for (const Hit& hit : *lists[l])
      {
        ++count[hit.Pixel - lowest];
      }
    }
  });
  int32_t at = 0;
  for (size_t pix = 0; pix < span; ++pix)
  {
    start[pix] = at;
    for (size_t l = 0; l < nlists; ++l)
    {
      int32_t& slot = slots[l * span + pix];
      const int32_t count = slot;
      slot = at;
      at += count;
    }
  }
  start[span] = at;
  std::vector<Hit> sorted(total);
  Hit* const base = sorted.data();  // (nothing indexed when empty)
  vtkSMPTools::For(0, static_cast<vtkIdType>(nlists), 1, [&](vtkIdType lb, vtkIdType le) {
    for (vtkIdType l = lb; l < le; ++l)
    {
      int32_t* slot = slots.data() + l * span;
      for (const Hit& hit : *lists[l])
      {
        base[slot[hit.Pixel - lowest]++] = hit;
      }
    }
  });
  vtkSMPThreadLocal<std::vector<std::pair<int32_t, int32_t>>> found;
  vtkSMPTools::For(0, static_cast<vtkIdType>(span), [&](vtkIdType begin, vtkIdType end) {
    std::vector<std::pair<int32_t, int32_t>>& out = found.Local();
    for (vtkIdType pix = begin; pix < end; ++pix)
    {
      Hit* first = base + start[pix];
      Hit* last = base + start[pix + 1];
      if (last - first < 2)
      {
        continue;  // no leaving followed by entering
      }
      // By t, ties by cell: the same order whatever the threads did.
      for (Hit* a = first + 1; a < last; ++a)
      {
        const Hit h = *a;
        Hit* b = a;
        for (; b > first && (h.T < b[-1].T || (h.T == b[-1].T && h.Tet < b[-1].Tet)); --b)
        {
          *b = b[-1];
        }
        *b = h;
      }
      int32_t left = -1;
      for (const Hit* h = first; h < last; ++h)
      {
        if (h->Tet < 0)
        {
          left = -(h->Tet + 1);
        }
        else
        {
          // (Neighbouring pixels mostly repeat a pair: kept once in a row,
          // the list to sort and deduplicate is a fraction of the pixels.)
          if (left >= 0 && left != h->Tet && (out.empty() || out.back() != std::make_pair(left, h->Tet)))
          {
            out.emplace_back(left, h->Tet);
          }
          left = -1;
        }
      }
    }
  });
  this->Constraints.clear();
  for (auto& f : found)
  {
    this->Constraints.insert(this->Constraints.end(), f.begin(), f.end());
  }
  vtkSMPTools::Sort(this->Constraints.begin(), this->Constraints.end());
  this->Constraints.erase(
    std::unique(this->Constraints.begin(), this->Constraints.end()), this->Constraints.end());
}

size_t ProjectedTetrahedraRasterizer::MemoryBytes() const
{
  size_t held = 0;
  if (this->Ahead)
  {
    held = sizeof(RasterThread) +
      VectorBytes(this->Ahead->Scratch.DI, this->Ahead->Scratch.DJ, this->Ahead->Scratch.Pixel);
  }
  if (this->Tiles)
  {
    for (const RasterThread& s : this->Tiles->Local)
    {
      held += sizeof(RasterThread) + VectorBytes(s.Scratch.DI, s.Scratch.DJ, s.Scratch.Pixel);
    }
  }
  return held + VectorBytes(this->Constraints, this->Screen, this->NearClip, this->FarClip,
    this->Order, this->PixelBox, this->Clipped, this->TileStart, this->TileFrom, this->TileItems,
    this->ChunkCount, this->RayLength, this->MinT, this->MaxT);
}

bool ProjectedTetrahedraRasterizer::ViewKey::operator==(const ViewKey& o) const
{
  // Bit for bit (the doubles by their bytes: -0 is not 0 here).
  return this->MeshSerial == o.MeshSerial && this->Sort == o.Sort && this->SortTime == o.SortTime &&
    std::memcmp(this->Projection, o.Projection, sizeof(this->Projection)) == 0 &&
    std::memcmp(this->Eye, o.Eye, sizeof(this->Eye)) == 0 &&
    std::memcmp(this->Direction, o.Direction, sizeof(this->Direction)) == 0 && this->Width == o.Width &&
    this->Height == o.Height && this->TileSize == o.TileSize && this->Parallel == o.Parallel;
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
  if (width > MaxImageSide || height > MaxImageSide)
  {
    error = "the image is wider or taller than " + std::to_string(MaxImageSide) + " pixels";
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
  double mm[16];
  vtkMatrix4x4::DeepCopy(mm, m);

  // Rays at pixel centres: NDC x = (2i + 1)/W - 1.
  RayFrame rf;
  rf.Parallel = camera->GetParallelProjection() != 0;

  // Everything up to the tiles' lists depends on this alone (the rays, the
  // projection, the sort's order with its gap relations, the pixel boxes):
  // where it is the last frame's, those are reused.
  const ViewPoint view = vtkTetFlowVisibilitySort::MakeViewPoint(camera, modelToWorld);
  ViewKey key;
  key.MeshSerial = mesh.Serial;
  key.Sort = sort;
  key.SortTime = sort->GetMTime();
  std::copy(mm, mm + 16, key.Projection);
  std::copy(view.Eye, view.Eye + 3, key.Eye);
  std::copy(view.Direction, view.Direction + 3, key.Direction);
  key.Width = width;
  key.Height = height;
  key.TileSize = this->TileSize;
  key.Parallel = rf.Parallel || view.Parallel;
  const bool reuse = this->ReuseUnchangedView && this->ViewValid && mesh.Serial != 0 && key == this->View;
  this->ViewValid = false;  // until this frame's tiles are made
  // A segment's end may be off by 1e-6 of the mesh's diagonal at most in
  // float (by the bound of ComputeScanPlanes; tetrahedra that could be off
  // more are scanned in double): with opacities of up to 30 a diagonal
  // (unit distances down to 1/30 of it) that is 3e-5 of a pixel's opacity.
  // (1e-7 sent 8-34 % of the tetrahedra to double; 1e-6 sends 1-6 %.)
  {
    const double* b = mesh.Bounds;
    const double diagonal = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
      (b[5] - b[4]) * (b[5] - b[4]));
    rf.ExactScale = diagonal > 0.0 ? std::ldexp(1.0, -22) / (1e-6 * diagonal) : 0.0;
  }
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
  if (!reuse)
  {
    const vtkIdType np = mesh.NumberOfPoints;
    this->Screen.resize(2 * np);
    this->NearClip.resize(np);
    this->FarClip.resize(np);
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
  }
  stats.ProjectSeconds = Now() - t0;
  if (this->Progress)
  {
    this->Progress(0.1);
  }

  // Each tetrahedron's pixel box (and whether it crosses the near plane),
  // independent of the order.
  const vtkIdType nt = mesh.NumberOfTets;
  this->PixelBox.resize(4 * nt);
  this->Clipped.resize(nt);
  // The classes are tallied here too (also independent of the order).
  static const int trianglesOfClass[5] = { 0, 3, 4, 2, 1 };
  const bool vectorBoxes = UsesAVX2();
  auto pixelBoxes = [&](vtkIdType b, vtkIdType e, ClassTally& tally) {
    for (vtkIdType t = b; t < e; ++t)
    {
#ifdef TETFLOW_AVX2_PATH
      // Four at a time where none crosses the near plane.
      int classOf[4];
      if (vectorBoxes && t % 4 == 0 && t + 4 <= e &&
        PixelBoxesFour(&mesh.Tets[4 * t], this->Screen.data(), this->NearClip.data(), this->FarClip.data(), width,
          height, &this->PixelBox[4 * t], &this->Clipped[t], classOf))
      {
        for (int lane = 0; lane < 4; ++lane)
        {
          if (classOf[lane] >= 0)
          {
            ++tally.ClassCounts[classOf[lane]];
            tally.Triangles += trianglesOfClass[classOf[lane]];
          }
        }
        t += 3;
        continue;
      }
#endif
      const int32_t* v = &mesh.Tets[4 * t];
      int16_t* box = &this->PixelBox[4 * t];
      box[0] = -1;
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
      box[0] = static_cast<int16_t>(std::max(0.0, x0));
      box[1] = static_cast<int16_t>(std::max(0.0, y0));
      box[2] = static_cast<int16_t>(std::min<double>(width - 1, x1));
      box[3] = static_cast<int16_t>(std::min<double>(height - 1, y1));
      if (behindNear > 0)
      {
        ++tally.ClassCounts[0];
        continue;
      }
      Vec2 q[4];
      for (int k = 0; k < 4; ++k)
      {
        q[k] = { this->Screen[2 * v[k]], this->Screen[2 * v[k] + 1] };
      }
      const int cls = ProjectionClass(q);
      ++tally.ClassCounts[cls];
      tally.Triangles += trianglesOfClass[cls];
    }
  };
  // The tiles, and each tetrahedron's (its box's) in them.
  const int ts = std::max(4, this->TileSize);
  const int tilesX = (width + ts - 1) / ts, tilesY = (height + ts - 1) / ts;
  const int ntiles = tilesX * tilesY;
  // What steps III-VI read (the tiles' lists once they are made).
  TileContext ctx;
  ctx.Mesh = &mesh;
  ctx.Gradients = mesh.ScalarGradients().data();
  ctx.Frame = &rf;
  ctx.Screen = this->Screen.data();
  ctx.PixelBox = this->PixelBox.data();
  ctx.Clipped = this->Clipped.data();
  ctx.Target.Width = width;
  ctx.Target.RayLength = this->RayLength.data();
  ctx.Target.MinT = minT;
  ctx.Target.MaxT = maxT;
  ctx.Target.RGBA = rgba;
  ctx.Target.TF = &tf;
  ctx.Width = width;
  ctx.Height = height;
  ctx.TileSize = ts;
  ctx.TilesX = tilesX;
  // A box's tiles (its corners are >= 0); by a shift where the tile size is
  // a power of two, as by default (four integer divisions a box were ~3 %
  // of Oxygen Post's frame).
  const int tileShift = (ts & (ts - 1)) == 0 ? __builtin_ctz(static_cast<unsigned>(ts)) : -1;
  auto forTilesOf = [ts, tilesX, tileShift](const int16_t* box, auto&& visit) {
    auto tileOf = [ts, tileShift](int v) { return tileShift >= 0 ? v >> tileShift : v / ts; };
    const int tx0 = tileOf(box[0]), tx1 = tileOf(box[2]), ty1 = tileOf(box[3]);
    for (int y = tileOf(box[1]); y <= ty1; ++y)
    {
      for (int x = tx0; x <= tx1; ++x)
      {
        visit(y * tilesX + x);
      }
    }
  };
  // Each tile's entries start where the tiles before it end: a prefix sum
  // of the counts (which do not depend on the order).  False if they do
  // not fit the 32-bit lists.
  auto tileStarts = [&](const int64_t* count) {
    this->TileStart.assign(ntiles + 1, 0);
    int64_t sum = 0;
    for (int tile = 0; tile < ntiles; ++tile)
    {
      this->TileStart[tile] = static_cast<int32_t>(std::min<int64_t>(sum, std::numeric_limits<int32_t>::max()));
      sum += count[tile];
    }
    if (sum > std::numeric_limits<int32_t>::max() - 1)
    {
      return false;
    }
    this->TileStart[ntiles] = static_cast<int32_t>(sum);
    this->TileItems.resize(sum);
    this->TileFrom.assign(this->TileStart.begin(), this->TileStart.end() - 1);
    ctx.TileStart = this->TileStart.data();
    ctx.TileFrom = this->TileFrom.data();
    ctx.TileItems = this->TileItems.data();
    return true;
  };
  // Appends the order's entries [begin, end) to their tiles' lists, each
  // tile's next free slot in fill: in the visibility order within a tile
  // when the entries come in order.
  auto binEntries = [&](vtkIdType begin, vtkIdType end, int64_t* fill) {
    for (vtkIdType i = begin; i < end; ++i)
    {
      // The boxes are read in visibility order, scattered: fetch ahead.
      __builtin_prefetch(&this->PixelBox[4 * this->Order[std::min(i + 32, end - 1)]]);
      const int32_t t = this->Order[i];
      const int16_t* box = &this->PixelBox[4 * t];
      if (box[0] >= 0)
      {
        forTilesOf(box, [&](int tile) { this->TileItems[fill[tile]++] = t; });
      }
    }
  };

  bool binned = false;
  auto sortAndBin = [&]() -> bool {
    // Step II: visibility sort.  A sort with a serial phase (the topological
    // sort's relaxation) has the other core bin meanwhile: the tiles' counts
    // (order-independent), then every entry appended to its tiles following
    // the order as it grows (so the tiles' lists are in order).  Measured on
    // Oxygen Post: Kahn's loop ~19 ms alone, ~23 ms with the pixel boxes
    // beside it, which then outlasted it; so the boxes come first, on both
    // cores.
    t0 = Now();
    if (sort->UsesRayConstraints())
    {
      this->FindRayConstraints(mesh, &rf, width, height);
      sort->SetRayConstraints(&this->Constraints);
    }
    ClassTally classes;
    vtkIdType rendered = 0;
    int cover[4] = { width, height, -1, -1 };
    // The boxes' union, the tetrahedra drawn and the tiles' counts, over
    // the tetrahedra tetAt(b .. e - 1).
    auto coverage = [&](vtkIdType b, vtkIdType e, auto&& tetAt, int64_t* count, vtkIdType& drawn, int* box4) {
      for (vtkIdType i = b; i < e; ++i)
      {
        const int16_t* box = &this->PixelBox[4 * tetAt(i)];
        if (box[0] < 0)
        {
          continue;
        }
        ++drawn;
        box4[0] = std::min<int>(box4[0], box[0]);
        box4[1] = std::min<int>(box4[1], box[1]);
        box4[2] = std::max<int>(box4[2], box[2]);
        box4[3] = std::max<int>(box4[3], box[3]);
        forTilesOf(box, [&](int tile) { ++count[tile]; });
      }
    };
    // (The boxes and classes are the projection's: their time is counted
    // there, not in the sort's.)
    const double boxesStart = Now();
    {
      // The boxes and classes first, on both cores: the serial phase then
      // runs without their memory traffic beside it.
      vtkSMPThreadLocal<ClassTally> tallies;
      vtkSMPTools::For(0, nt, [&](vtkIdType b, vtkIdType e) { pixelBoxes(b, e, tallies.Local()); });
      for (const ClassTally& t : tallies)
      {
        for (int c = 0; c < 5; ++c)
        {
          classes.ClassCounts[c] += t.ClassCounts[c];
        }
        classes.Triangles += t.Triangles;
      }
    }
    const double boxesSeconds = Now() - boxesStart;
    stats.ProjectSeconds += boxesSeconds;
    bool fits = true;
    sort->SetConcurrentWork([&] {
      this->ChunkCount.assign(ntiles, 0);
      coverage(0, nt, [](vtkIdType t) { return t; }, this->ChunkCount.data(), rendered, cover);
      fits = tileStarts(this->ChunkCount.data());
      if (!fits)
      {
        return;
      }
      int64_t* fill = this->ChunkCount.data();
      std::copy(this->TileStart.begin(), this->TileStart.end() - 1, fill);
      if (!this->Ahead)
      {
        this->Ahead.reset(new RasterThread);
      }
      this->Ahead->Fragments = 0;
      this->Ahead->Batch.SawOpaque = false;
      // Caught up with the sort: raster the tile with the most items waiting
      // (a prefix of its list, which grows in order; front to back, the rest
      // composites under it later), at most 256 of them, 32 at a time, and
      // none more once the sort is done, so that the sort's end waits little
      // (SPX's large tetrahedra made 256 of them ~2 ms).  Whether there was
      // one worth it.
      auto rasterAhead = [&] {
        int best = -1;
        int64_t most = 63;
        for (int tile = 0; tile < ntiles; ++tile)
        {
          if (fill[tile] - this->TileFrom[tile] > most)
          {
            most = fill[tile] - this->TileFrom[tile];
            best = tile;
          }
        }
        if (best < 0)
        {
          return false;
        }
        const int32_t end = this->TileFrom[best] + static_cast<int32_t>(std::min<int64_t>(most, 256));
        int32_t at = this->TileFrom[best];
        while (at < end)
        {
          const int32_t next = std::min(end, at + 32);
          RasterTileItems(ctx, *this->Ahead, best, at, next);
          at = next;
          if (sort->PeekOrder() >= nt)
          {
            break;
          }
        }
        this->Ahead->Batch.Flush(tf, rgba);
        this->TileFrom[best] = at;
        return true;
      };
      for (vtkIdType done = 0; done < nt;)
      {
        vtkIdType ready = sort->PeekOrder();
        if (ready <= done)
        {
          if (rasterAhead())
          {
            continue;
          }
          ready = sort->WaitForOrder(done);
        }
        binEntries(done, ready, fill);
        done = ready;
      }
      binned = true;
    });
    sort->ComputeOrder(mesh, view, this->Order);
    const bool concurrent = !sort->ConcurrentWorkPending();
    for (int c = 0; c < 5; ++c)
    {
      stats.ClassCounts[c] = classes.ClassCounts[c];
    }
    stats.Triangles = classes.Triangles;
    sort->SetRayConstraints(nullptr);
    stats.RayConstraints = static_cast<vtkIdType>(this->Constraints.size());
    stats.CycleBreaks = sort->GetNumberOfCycleBreaks();
    stats.SortSeconds = Now() - t0 - boxesSeconds;
    if (this->Progress)
    {
      this->Progress(0.3);
    }

    // Bin the order into tiles, if the sort had no serial phase to do it in:
    // the order cut into chunks, counted per tile in parallel; each chunk
    // then writes its entries after those of the chunks before it, so every
    // tile's list is in the visibility order.
    t0 = Now();
    const vtkIdType norder = static_cast<vtkIdType>(this->Order.size());
    if (concurrent && !fits)
    {
      error = "too many tile entries";
      return false;
    }
    if (!binned)
    {
      const vtkIdType chunks = std::min<vtkIdType>(64, std::max<vtkIdType>(1, norder / 4096));
      const vtkIdType chunk = (norder + chunks - 1) / chunks;
      this->ChunkCount.assign(static_cast<size_t>(chunks) * ntiles, 0);
      std::vector<vtkIdType> renderedIn(chunks, 0);
      std::vector<std::array<int, 4>> coveredIn(chunks, { { width, height, -1, -1 } });
      vtkSMPTools::For(0, chunks, 1, [&](vtkIdType cb, vtkIdType ce) {
        for (vtkIdType c = cb; c < ce; ++c)
        {
          const vtkIdType end = std::min(norder, (c + 1) * chunk);
          coverage(c * chunk, end, [&](vtkIdType i) {
            // The boxes are read in visibility order, scattered: fetch ahead.
            __builtin_prefetch(&this->PixelBox[4 * this->Order[std::min(i + 32, end - 1)]]);
            return this->Order[i];
          }, &this->ChunkCount[c * ntiles], renderedIn[c], coveredIn[c].data());
        }
      });
      std::vector<int64_t> total(ntiles, 0);
      for (vtkIdType c = 0; c < chunks; ++c)
      {
        rendered += renderedIn[c];
        cover[0] = std::min(cover[0], coveredIn[c][0]);
        cover[1] = std::min(cover[1], coveredIn[c][1]);
        cover[2] = std::max(cover[2], coveredIn[c][2]);
        cover[3] = std::max(cover[3], coveredIn[c][3]);
        for (int tile = 0; tile < ntiles; ++tile)
        {
          total[tile] += this->ChunkCount[c * ntiles + tile];
        }
      }
      if (!tileStarts(total.data()))
      {
        error = "too many tile entries";
        return false;
      }
      // Where chunk c's entries of each tile start.
      for (int tile = 0; tile < ntiles; ++tile)
      {
        int64_t at = this->TileStart[tile];
        for (vtkIdType c = 0; c < chunks; ++c)
        {
          const int64_t v = this->ChunkCount[c * ntiles + tile];
          this->ChunkCount[c * ntiles + tile] = at;
          at += v;
        }
      }
      vtkSMPTools::For(0, chunks, 1, [&](vtkIdType cb, vtkIdType ce) {
        for (vtkIdType c = cb; c < ce; ++c)
        {
          binEntries(c * chunk, std::min(norder, (c + 1) * chunk), &this->ChunkCount[c * ntiles]);
        }
      });
    }
    std::copy(cover, cover + 4, stats.CoveredBox);
    stats.RenderedTetrahedra = rendered;
    stats.BinSeconds = Now() - t0;
    return true;
  };
  if (reuse)
  {
    // The last frame's order and tiles, none of them rasterized yet.
    this->TileFrom.assign(this->TileStart.begin(), this->TileStart.end() - 1);
    ctx.TileStart = this->TileStart.data();
    ctx.TileFrom = this->TileFrom.data();
    ctx.TileItems = this->TileItems.data();
    FrameStatistics cached = this->ViewStats;
    cached.ProjectSeconds = stats.ProjectSeconds;
    cached.SortSeconds = cached.BinSeconds = 0.0;
    cached.ReusedView = true;
    stats = cached;
  }
  else if (!sortAndBin())
  {
    return false;
  }
  else
  {
    this->ViewStats = stats;
  }
  this->View = key;
  this->ViewValid = true;
  if (this->Progress)
  {
    this->Progress(0.4);
  }

  // Steps III-VI, tiles in parallel.
  t0 = Now();
  // (After the rasterizing done during the sort, if any.)
  const RasterThread* ahead = binned ? this->Ahead.get() : nullptr;
  if (!this->Tiles)
  {
    this->Tiles.reset(new TileThreads);
  }
  vtkSMPThreadLocal<RasterThread>& local = this->Tiles->Local;
  for (RasterThread& s : local)
  {
    s.Fragments = 0;
    s.Batch.Count = 0;
    s.Batch.SawOpaque = false;
  }
  TileWorker worker{ ctx, local, ahead && ahead->Batch.SawOpaque };
  vtkSMPTools::For(0, ntiles, 1, worker);
  stats.Fragments += ahead ? ahead->Fragments : 0;
  for (const RasterThread& s : local)
  {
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
