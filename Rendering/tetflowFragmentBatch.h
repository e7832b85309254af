// Fragments waiting to be integrated and composited (step VI in batches).
//
// Scan conversion appends one fragment per pixel a tetrahedron covers: the
// pixel, the scalar at the ray's entry and exit, and the segment's length.
// A segment's own colour and opacity do not depend on what lies in front of
// or behind it, so a batch integrates all its fragments independently and
// only then composites them into the image, in the order they came (that
// is the visibility order at every pixel).  With AVX2: first every fragment
// within one linear piece of the transfer function, eight at a time in
// float; then the rest walked piece by piece, eight at a time in float
// (those that end within two pieces by a kernel of their own);
// pieces deeper than 2, and everything without AVX2, one at a time in the
// scalar code, in double.  All compute the formulas of
// tetflowRaySegmentIntegral.h; the float ones keep their thin-segment
// weights (1 - Psi, 1 - zeta) as series of their own, which lose no digits
// to cancellation.

#ifndef tetflowFragmentBatch_h
#define tetflowFragmentBatch_h

#include <cstdint>

namespace tetflow
{
struct TransferFunction;

struct FragmentBatch
{
  // (1024: against 512, frames -1 % on Blunt Fin and Oxygen Post, fewer
  // flushes to set up; 2048 and 256 slower.)
  static constexpr int Capacity = 1024;
  // Room past Capacity for a whole vector of 8 lanes written at Count.
  static constexpr int Slack = 8;
  /** Opacity from which a pixel takes no more fragments: the composite
   *  adds nothing to it (so what a pixel holds does not depend on where
   *  batches were flushed), and scan conversion skips its fragments once it
   *  knows (an optimization only). */
  static constexpr float Opaque = 0.9999999f;
  int Count = 0;
  /** Whether a flush made a pixel opaque, or the caller says one may be:
   *  until then scan conversion need not read the pixels' opacity. */
  bool SawOpaque = false;
  int32_t Pixel[Capacity + Slack];
  float Front[Capacity + Slack];   // scalar where the ray enters the segment
  float Back[Capacity + Slack];    // and where it leaves
  float Length[Capacity + Slack];  // model-space length
  float Color[4][Capacity];  // the integral: premultiplied r, g, b and opacity
  /** The walk's recent record, which picks its kernel (see Flush): lanes
   *  walked from their first interval, of them those that crossed a second
   *  node, and the flushes. */
  int TwoPieceLanes = 0, TwoPieceLanesCrossingTwice = 0;
  unsigned Flushes = 0;  // (wraps around)

  bool Full() const { return this->Count == Capacity; }
  void Add(int32_t pixel, float front, float back, float length)
  {
    this->Pixel[this->Count] = pixel;
    this->Front[this->Count] = front;
    this->Back[this->Count] = back;
    this->Length[this->Count] = length;
    ++this->Count;
  }

  /** Integrates every fragment, composites them front to back under the
   *  float RGBA image in the order they were added, and empties the batch. */
  void Flush(const TransferFunction& tf, float* rgba);
};
}

#endif
