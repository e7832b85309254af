/**
 * @class   vtkCompositionNetworkSimulator
 * @brief   Step VII of the paper's Figure 6 on a modelled network: the
 *          boards' layers are composited by a topology's schedule of
 *          screen-region messages, and a timing model gives each board's
 *          timeline and the frame time.
 *
 * Topologies (Wittenbrink 1998, Sections 2 and 5):
 * - SEQUENTIAL_SEND: every board sends its whole layer to one shader board,
 *   which composites the layers in view order (the paper's choice for
 *   PixelFlow: 0.001 s a 1280x1024 layer, 27 frames/s for 36 boards);
 * - LINEAR_CHAIN: PixelFlow's daisy chain, in view order: each board
 *   composites its layer behind what arrives from the board in front of it
 *   and passes each screen region on as soon as it is done (pipelined);
 * - BINARY_TREE: pairwise combining of neighbours in view order, log2 R
 *   rounds;
 * - BINARY_SWAP (Ma et al.): in each round partners swap halves of their
 *   share of the screen, so that every board composites 1/R of it, then
 *   the shares are gathered (boards beyond a power of two fold in first);
 * - DIRECT_SEND: board k owns every R-th screen region; every board sends
 *   each region to its owner, the owners composite, then gather.
 * Every topology composites in the view's front-to-back order, so all give
 * the same image as the ordered composite (to rounding).
 *
 * The unit of transfer is a screen region (PixelFlow's 64x128 pixels by
 * default).  A message costs LinkLatency + bytes / LinkBandwidth; a board
 * sends one message at a time and receives one at a time; compositing a
 * region costs its pixels / CompositeRate.  Each board starts sending when
 * its own rendering is done (RenderTimes), so rendering and compositing
 * overlap as the paper's Section 4 describes.
 */

#ifndef vtkCompositionNetworkSimulator_h
#define vtkCompositionNetworkSimulator_h

#include "tetflowSimulatorModule.h"
#include "vtkObject.h"

#include <string>
#include <vector>

class TETFLOWSIMULATOR_EXPORT vtkCompositionNetworkSimulator : public vtkObject
{
public:
  static vtkCompositionNetworkSimulator* New();
  vtkTypeMacro(vtkCompositionNetworkSimulator, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Topologies
  {
    SEQUENTIAL_SEND = 0,
    LINEAR_CHAIN = 1,
    BINARY_TREE = 2,
    BINARY_SWAP = 3,
    DIRECT_SEND = 4
  };
  vtkSetClampMacro(Topology, int, SEQUENTIAL_SEND, DIRECT_SEND);
  vtkGetMacro(Topology, int);
  static const char* GetTopologyName(int topology);

  ///@{
  /**
   * Binary swap's schedule, shared with the real network
   * (vtkPCompositionNetworkImageFilter): the boards that take part after
   * folding the first R - P pairs of neighbours in the front-to-back order
   * (P the largest power of two <= R; pair i is order[2i] in front of
   * order[2i + 1]), and one exchange step: for step `bit`, board k keeps
   * the half of its regions `next[k]` (the lower of k and k ^ bit the
   * first half).
   */
  static std::vector<int> BinarySwapBoards(const std::vector<int>& order, int& folds);
  static void BinarySwapStep(const std::vector<std::vector<int>>& share, int bit,
    std::vector<std::vector<int>>& next);
  ///@}

  ///@{
  /** Screen region (unit of transfer), pixels.  Default 64 x 128. */
  vtkSetVector2Macro(RegionSize, int);
  vtkGetVector2Macro(RegionSize, int);
  ///@}

  ///@{
  /** Timing model.  Defaults: PixelFlow's, one receiver using half of the
   *  2 x 5.96 GB/s network, 5 bytes a pixel, no latency, compositing at
   *  1e9 pixels/s a board. */
  vtkSetMacro(LinkBandwidth, double);   // bytes/s
  vtkGetMacro(LinkBandwidth, double);
  vtkSetMacro(LinkLatency, double);     // s a message
  vtkGetMacro(LinkLatency, double);
  vtkSetMacro(BytesPerPixel, double);
  vtkGetMacro(BytesPerPixel, double);
  vtkSetMacro(CompositeRate, double);   // pixels/s a board
  vtkGetMacro(CompositeRate, double);
  ///@}

  /** Why the parameters above cannot be timed (a bandwidth, composite
   *  rate or region size that is not positive, anything not finite), or
   *  empty.  Run() refuses them; the image filters check first. */
  std::string ParameterError();
  /** Forgets the last Run's results (its frame time, bytes, messages and
   *  timeline), as a failed Run does. */
  void ClearResults();

  /**
   * Composites R layers (width * height * 4 premultiplied floats each) in
   * the front-to-back order `order` (board indices) through the topology
   * into out, and simulates the timeline; renderTimes (R seconds, or
   * null for zeros) is when each board's layer is ready.  coveredBoxes
   * (4 ints a layer, x0 y0 x1 y1 inclusive; x0 > x1 for none, or null):
   * outside its box a layer is known to be empty, and its pixels there are
   * not touched (the timeline still sends every region, as PixelFlow's
   * lock-step network does).  The layers are read, not copied, until a
   * board composites into its own (the chain, tree, swap and direct
   * topologies); the sequential send composites each region of the output
   * in parallel.
   */
  bool Run(int width, int height, const std::vector<const float*>& layers,
    const std::vector<int>& order, const double* renderTimes, float* out,
    const int* coveredBoxes = nullptr);

  /** Frame time of the last Run (the last event's end). */
  vtkGetMacro(FrameTime, double);
  /** Bytes sent over the network in the last Run. */
  vtkGetMacro(BytesSent, double);
  vtkGetMacro(NumberOfMessages, vtkIdType);

  /** The timeline of the last Run as JSON: per board, its events
   *  {"kind": "render"|"send"|"receive"|"composite", "start", "end"}. */
  std::string GetTimelineJSON();

protected:
  vtkCompositionNetworkSimulator() = default;
  ~vtkCompositionNetworkSimulator() override = default;

  int Topology = SEQUENTIAL_SEND;
  int RegionSize[2] = { 64, 128 };
  double LinkBandwidth = 5.96 * 1073741824.0;
  double LinkLatency = 0.0;
  double BytesPerPixel = 5.0;
  double CompositeRate = 1e9;
  double FrameTime = 0.0;
  double BytesSent = 0.0;
  vtkIdType NumberOfMessages = 0;

  struct Event
  {
    int Board;
    int Kind;  // 0 render, 1 send, 2 receive, 3 composite
    double Start, End;
  };
  std::vector<Event> Events;

private:
  vtkCompositionNetworkSimulator(const vtkCompositionNetworkSimulator&) = delete;
  void operator=(const vtkCompositionNetworkSimulator&) = delete;
};

#endif
