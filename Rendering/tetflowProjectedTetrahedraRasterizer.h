// Steps III-VI of the paper's Figure 1 for one renderer board: classify each
// tetrahedron's projection (Shirley-Tuchman classes 1-4 and their 1-4
// triangles around the thick vertex, for the statistics), find the pixels
// it covers and at each integrate the ray segment through it exactly.
//
// Pixel (i, j)'s ray is o + t d (o on the near plane, o + d on the far
// plane, both affine in the pixel indices).  A face crosses it at t =
// n.(q - o) / n.d, numerator and denominator affine too; the segment inside
// the tetrahedron runs from the last face entered to the first left
// (tetflowScanSetup.h sets the planes up, tetflowScanConversion.h finds the
// pixels and segments).  The scalar is linear in the tetrahedron, hence in
// t, and the transfer function is integrated exactly between the two
// scalars (tetflowFragmentBatch.h, tetflowRaySegmentIntegral.h).
// Tetrahedra that cross the near plane are clipped, not dropped: their
// segments start at t >= 0.
//
// The screen is cut into tiles; the front-to-back order is binned into
// per-tile lists, and tiles are rendered in parallel (vtkSMPTools).  Each
// pixel belongs to one tile and sees its tetrahedra in visibility order, so
// the result does not depend on the number of threads.

#ifndef tetflowProjectedTetrahedraRasterizer_h
#define tetflowProjectedTetrahedraRasterizer_h

#include "tetflowTransferFunction.h"
#include "vtkTetFlowVisibilitySort.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

class vtkCamera;
class vtkMatrix4x4;

namespace tetflow
{
struct PreparedMesh;
struct RasterThread;
struct TileThreads;

struct FrameStatistics
{
  vtkIdType Tetrahedra = 0;          // in the mesh
  vtkIdType RenderedTetrahedra = 0;  // not culled
  vtkIdType ClassCounts[5] = { 0, 0, 0, 0, 0 };  // [0] clipped at the near plane, [1..4] classes
  vtkIdType Triangles = 0;
  vtkIdType Fragments = 0;           // pixel-tetrahedron integrations
  vtkIdType CycleBreaks = 0;
  vtkIdType RayConstraints = 0;     // relations across gaps given to the sort
  double SortSeconds = 0, ProjectSeconds = 0, BinSeconds = 0, RasterSeconds = 0, TotalSeconds = 0;
  double CompositeSeconds = 0;       // the boards' layers through the network (R > 1)
  int CoveredBox[4] = { 0, 0, -1, -1 };  // pixels x0 y0 x1 y1 (inclusive) that may be non-empty
  std::string SortName;
  bool ReusedView = false;  // the projection, order and tiles were the last frame's (same view)
};

class ProjectedTetrahedraRasterizer
{
public:
  ProjectedTetrahedraRasterizer();
  ~ProjectedTetrahedraRasterizer();
  /** Renders mesh into rgba (width*height*4 floats, premultiplied, row 0 at
   *  the bottom), cleared first.  depth: optional window depth values in
   *  [0, 1] (width*height) of opaque geometry that the rays stop at.
   *  modelToWorld may be null.  clipBox: optional region (xmin, xmax, ymin,
   *  ymax, zmin, zmax, model coordinates) that every ray segment is clipped
   *  to: a board's share of a tetrahedron that crosses its region's
   *  boundary (the paper's Figure 10).  Returns false with error set on bad
   *  input. */
  bool Render(const PreparedMesh& mesh, const TransferFunction& tf, vtkTetFlowVisibilitySort* sort,
    vtkCamera* camera, vtkMatrix4x4* modelToWorld, int width, int height, const float* depth,
    float* rgba, FrameStatistics& stats, std::string& error, const double* clipBox = nullptr);

  int TileSize = 64;
  /** Whether a frame whose view is the last frame's reuses its projection,
   *  visibility order and tile lists, rendering only steps III-VI again:
   *  the same mesh (PreparedMesh::Serial), sort (object and modification
   *  time), projection matrix, image size and tile size, bit for bit.  What
   *  may differ is what those steps read afresh: the transfer function, the
   *  depth buffer and the clip box.  The image is the same bits as without. */
  bool ReuseUnchangedView = true;
  /** The widest and tallest image (the pixel boxes are 16-bit). */
  static constexpr int MaxImageSide = 32767;
  /** Bytes held by the per-frame buffers (kept between frames). */
  size_t MemoryBytes() const;
  /** Called on the calling thread between stages, with the fraction done. */
  std::function<void(double)> Progress;

private:
  // The relations of cells across gaps along the pixels' rays (frame is
  // the RayFrame of this render), for sorts that use them.
  void FindRayConstraints(const PreparedMesh& mesh, const void* frame, int width, int height);
  std::vector<std::pair<int32_t, int32_t>> Constraints;

  // Per-frame buffers, kept between frames to avoid allocation.
  std::vector<double> Screen;   // x, y per point (pixel units, centre of pixel i at x = i)
  std::vector<float> NearClip;  // z + w in clip space (>= 0: in front of the near plane)
  std::vector<float> FarClip;   // w - z
  std::vector<int32_t> Order;
  std::vector<int16_t> PixelBox;  // 4 per tet: x0, y0, x1, y1, inclusive (x0 < 0: culled)
  std::vector<uint8_t> Clipped;
  std::vector<int32_t> TileStart, TileItems;
  std::vector<int32_t> TileFrom;        // per tile, its first item not rasterized during the sort
  std::unique_ptr<RasterThread> Ahead;  // the rasterizing done during the sort
  std::unique_ptr<TileThreads> Tiles;   // the tile workers' batches and scratch
  std::vector<int64_t> ChunkCount;  // binning: per chunk of the order and tile
  std::vector<float> RayLength, MinT, MaxT;

  // What the buffers above hold the projection, order and tiles of (valid
  // only after a frame that made them all), and that frame's statistics
  // of them.
  struct ViewKey
  {
    uint64_t MeshSerial = 0;
    const void* Sort = nullptr;
    vtkMTimeType SortTime = 0;
    double Projection[16] = {};
    double Eye[3] = {}, Direction[3] = {};
    int Width = 0, Height = 0, TileSize = 0;
    bool Parallel = false;
    bool operator==(const ViewKey& o) const;
  };
  bool ViewValid = false;
  ViewKey View;
  FrameStatistics ViewStats;
};

}

#endif
