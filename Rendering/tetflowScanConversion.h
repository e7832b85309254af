// Step V, scan conversion: which pixels of a rectangle a tetrahedron covers,
// and the segment of each pixel's ray inside it.
//
// A tetrahedron is the intersection of its four face half-spaces, so along
// a pixel's ray o + t d it is the interval
//
//   t_in  = max(t_min, max over faces with n.d < 0 of t_f),
//   t_out = min(t_max, min over faces with n.d > 0 of t_f),
//   t_f   = n.(a - o) / n.d     (n outward, a on the face),
//
// empty where t_out <= t_in or a face parallel to the ray has the ray
// outside.  Numerator and denominator are affine in the pixel indices.  No
// triangle edges and no tie rules are needed: the segment's length goes
// continuously to 0 at the projection's silhouette, so a ray through a
// shared edge or vertex adds nothing twice, and the tetrahedra that share
// a face meet at the same t (up to rounding) on either side of it.
//
// The pixels tested are those of each row within the convex hull of the
// four vertices' projections (the silhouette), packed into one list, so
// that the vector kernel's lanes are nearly all pixels the tetrahedron
// covers.  The per-pixel arithmetic is in float, relative to the rectangle's corner
// and to a ray parameter TRef at the tetrahedron (the setup, in double,
// subtracts TRef n.d from each numerator): every quantity is then of the
// tetrahedron's own size, so float keeps ~7 digits of the segment's length
// even far from the camera.  The AVX2 kernel does eight pixels of the list
// at once and writes the fragments it finds packed into the batch; the scalar
// kernel does the same operations in the same order (the same fused
// multiply-adds, through std::fma, and no others; exact division), so both
// find the same fragments.  The
// few tetrahedra whose faces float cannot place well enough (nearly
// edge-on to the rays) go through a double kernel instead, in both.

#ifndef tetflowScanConversion_h
#define tetflowScanConversion_h

#include <cstdint>
#include <vector>

namespace tetflow
{
struct FragmentBatch;
struct TransferFunction;

/** One tetrahedron over the pixel rectangle [X0, X1] x [Y0, Y1]; at pixel
 *  (X0 + di, Y0 + dj) each affine function is f[0] + f[1] di + f[2] dj. */
struct ScanSetup
{
  int X0, Y0, X1, Y1;
  float Num[4][3];  // n.(a - o) - TRef n.d, per face
  float Den[4][3];  // n.d
  float S[3];       // the scalar at t = TRef along the ray
  float T[3];       // its change per unit t
  float TRef;
  /** The vertices' projections (pixel units), whose convex hull bounds
   *  the pixels to test; without it (a tetrahedron crossing the near
   *  plane) every pixel of the rectangle is tested. */
  double Q[4][2];
  bool HasSilhouette;
  /** The same planes in double, for a tetrahedron that float cannot scan
   *  to the renderer's accuracy (a face nearly edge-on to the rays; see
   *  ComputeScanPlanes): used where UseExact. */
  struct
  {
    double Num[4][3], Den[4][3], S[3], T[3], TRef;
  } Exact;
  bool UseExact = false;
};

/** Per-thread room for one rectangle's candidate pixels. */
struct ScanScratch
{
  std::vector<float> DI, DJ;  // offsets from the rectangle's corner
  std::vector<int32_t> Pixel;
};

/** The image and its per-pixel ray data, shared by all tetrahedra. */
struct ScanTarget
{
  int Width;
  const float* RayLength;  // |d| per pixel
  const float* MinT;       // per pixel, or null (then 0: the near plane)
  const float* MaxT;       // per pixel, or null (then 1: the far plane)
  float* RGBA;             // pixels already opaque are skipped
  const TransferFunction* TF;  // to flush the batch when it fills
};

/** Appends a fragment (pixel, scalar at entry and exit, length) to batch
 *  for every pixel of the rectangle whose ray passes through the
 *  tetrahedron, in row order; returns how many. */
int64_t ScanConvert(
  const ScanSetup& setup, const ScanTarget& target, ScanScratch& scratch, FragmentBatch& batch);
}

#endif
