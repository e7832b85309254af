/**
 * @class   vtkPCompositionNetworkImageFilter
 * @brief   vtkCompositionNetworkImageFilter across MPI ranks: each rank is
 *          one renderer board of the composition network, with real
 *          messages (Wittenbrink 1998, Figure 6, distributed).
 *
 * With a controller of P > 1 processes, every rank's input piece (any
 * cells, any distribution, possibly empty) goes to rank 0, which runs step
 * I on the whole and cuts it into P regions with vtkObjectSpacePartitioner
 * (PartitionMethod, PartitionCost); rank r receives only region r's cells
 * and its box.  Each rank renders its layer with every ray segment clipped
 * to its box, the near and far planes fitted to the whole mesh, and the
 * layers travel over the controller in the view's order of the regions
 * (vtkLayerVisibilityOrder), through the network topology
 * (GetNetwork()->GetTopology(): sequential send to rank 0, linear chain,
 * binary tree, binary swap with folding, direct send) in screen-region
 * messages (the network's RegionWidth x RegionHeight).  Rank 0's output is
 * the composite, equal to the single-process image to rounding; the other
 * ranks output an empty image.  With one process it is
 * vtkCompositionNetworkImageFilter.
 *
 * Measured per rank and gathered on rank 0: the seconds spent receiving the
 * piece, rendering, and compositing/communicating, and the bytes sent
 * (GetRankTime, GetRankBytesSent).  GetReusedView() says on every rank
 * whether every rank with cells reused its view (a rank whose region is
 * empty has nothing to make or keep).  Every rank agrees on failure: an error
 * on any rank (a bad input, an empty mesh) makes all of them return an
 * error, none waits forever.
 */

#ifndef vtkPCompositionNetworkImageFilter_h
#define vtkPCompositionNetworkImageFilter_h

#include "tetflowRenderingModule.h"
#include "vtkCompositionNetworkImageFilter.h"
#include "vtkSmartPointer.h"      // for Distribution
#include "vtkUnstructuredGrid.h"  // for Distribution

#include <string>
#include <vector>

class vtkMultiProcessController;

class TETFLOWRENDERING_EXPORT vtkPCompositionNetworkImageFilter : public vtkCompositionNetworkImageFilter
{
public:
  static vtkPCompositionNetworkImageFilter* New();
  vtkTypeMacro(vtkPCompositionNetworkImageFilter, vtkCompositionNetworkImageFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** The processes; default the global controller (none: serial). */
  virtual void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

  enum Phases
  {
    PHASE_DISTRIBUTE = 0,  // gathering the input, partitioning, receiving the region
    PHASE_RENDER = 1,      // steps II-VI on the rank's region
    PHASE_COMPOSITE = 2,   // the network: messages and compositing, until rank 0 has the image
    PHASE_TOTAL = 3
  };
  /** Seconds rank r spent in a phase of the last frame (on rank 0; -1 if unknown). */
  double GetRankTime(int rank, int phase);
  /** Bytes rank r sent in the composition network in the last frame (on rank 0). */
  double GetRankBytesSent(int rank);
  /** Messages rank r sent in the composition network in the last frame (on rank 0). */
  int GetRankMessages(int rank);
  /** Tetrahedra of rank r's region in the last frame (on rank 0). */
  vtkIdType GetRankTetrahedra(int rank);
  /**
   * The simulator's prediction for the same frame (on rank 0): the
   * network (GetNetwork(), same topology and regions) with its link and
   * compositing rates measured on this machine first -- a ping-pong between
   * ranks 0 and 1 (latency from 8-byte messages, bandwidth from
   * region-sized ones) and rank 0 compositing a frame -- and 16 bytes a
   * pixel, every board starting at once (the measured phase starts after
   * a barrier).  Compare with GetRankTime(r, PHASE_COMPOSITE).
   */
  vtkGetMacro(PredictedNetworkTime, double);
  vtkGetMacro(MeasuredLinkLatency, double);
  vtkGetMacro(MeasuredLinkBandwidth, double);
  vtkGetMacro(MeasuredCompositeRate, double);
  /** The predicted timeline (vtkCompositionNetworkSimulator::GetTimelineJSON). */
  const char* GetPredictedTimelineJSON() { return this->PredictedTimeline.c_str(); }

  /** Number of processes of the last frame. */
  int GetNumberOfRanks() { return static_cast<int>(this->RankTimes.size() / 4); }

protected:
  vtkPCompositionNetworkImageFilter();
  ~vtkPCompositionNetworkImageFilter() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkMultiProcessController* Controller = nullptr;
  std::vector<double> RankTimes;  // 4 per rank
  std::vector<double> RankBytes;
  std::vector<double> RankMessages;
  std::vector<double> RankTets;
  double PredictedNetworkTime = 0.0;
  double MeasuredLinkLatency = 0.0;
  double MeasuredLinkBandwidth = 0.0;
  double MeasuredCompositeRate = 0.0;
  std::string PredictedTimeline;

private:
  // The schedule of the network over the controller: composites this
  // rank's layer with the others' in the given front-to-back order of
  // ranks; on return rank 0 holds the image in `image`.
  bool RunNetwork(const std::vector<int>& order, int width, int height, float* layer, float* image,
    double& bytes, int& messages);
  bool Agree(bool ok);
  // The last distribution (gather, step I, partition, this rank's region),
  // kept while every rank's input, the scalar array, the partition and the
  // number of ranks stay the same: then the region is the same object, the
  // engine keeps its prepared mesh, and a frame of the same view reuses
  // its order and tiles (ReuseUnchangedView).
  struct Distribution
  {
    bool Valid = false;
    const void* Input = nullptr;
    vtkMTimeType InputTime = 0;
    std::string Key;  // ranks, partition, the array selection
    vtkSmartPointer<vtkUnstructuredGrid> Region;
    std::vector<double> Boxes, Bounds;
    int CellScalars = 0;
  };
  Distribution Last;
  std::string DistributionKey(int ranks);
  // The link and compositing rates of this machine, then the simulator's
  // run of the same network with them (collective; results on rank 0).
  void Predict(const std::vector<int>& order, int width, int height);

  vtkPCompositionNetworkImageFilter(const vtkPCompositionNetworkImageFilter&) = delete;
  void operator=(const vtkPCompositionNetworkImageFilter&) = delete;
};

#endif
