<ServerManagerConfiguration>
  <!-- TetFlow's proxies for ParaView 5.11 (the plugin "TetFlow"). -->
  <ProxyGroup name="sources">
    <SourceProxy name="TetFlowOFFReader" class="vtkOFFTetrahedraReader" label="TetFlow OFF Reader">
      <Documentation short_help="Reads the classic .off tetrahedral format (ZSweep/HAVS datasets).">
        Reads the .off tetrahedral format of the ZSweep and HAVS datasets: a header with the point and
        tetrahedron counts, the points with their scalar, then four point indices per tetrahedron.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>The .off file.</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="off" file_description="OFF Tetrahedral Mesh (TetFlow)"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="TetFlowTetGenReader" class="vtkTetGenMeshReader" label="TetFlow TetGen Reader">
      <Documentation short_help="Reads a TetGen mesh (.node and .ele).">
        Reads TetGen's .node (points and attributes) and .ele (tetrahedra and region attributes) files;
        either file name may be given.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>The .node or .ele file.</Documentation>
      </StringVectorProperty>
      <Hints>
        <ReaderFactory extensions="node ele" file_description="TetGen Mesh (TetFlow)"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="filters">
    <SourceProxy name="TetFlowRender" class="vtkPCompositionNetworkImageFilter"
                 label="TetFlow Render">
      <Documentation short_help="Volume-renders tetrahedra into an image over a composition network.">
        Projected-tetrahedra volume rendering (Wittenbrink 1998): the exact ray-segment integral per
        pixel, the mesh partitioned into renderer boards whose layers are composited in view order over
        the composition network. Output: an image with the premultiplied float array RGBA. In parallel
        (mpirun pvbatch) each rank is one board and the layers travel between ranks; the image is on
        rank 0.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="any" number_of_components="1"/>
        <Documentation>Any dataset with 3D cells (non-tetrahedra are split) and a scalar.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point or cell array to render.</Documentation>
      </StringVectorProperty>
      <ProxyProperty name="ColorTransferFunction" command="SetColorTransferFunction">
        <ProxyGroupDomain name="groups">
          <Group name="lookup_tables"/>
        </ProxyGroupDomain>
        <Documentation>The colour map (ParaView's, e.g. GetColorTransferFunction('Scalar')).</Documentation>
      </ProxyProperty>
      <ProxyProperty name="ScalarOpacityFunction" command="SetScalarOpacityFunction">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions"/>
        </ProxyGroupDomain>
        <Documentation>The opacity map (ParaView's, e.g. GetOpacityTransferFunction('Scalar')). Without both maps,
        a grey ramp with opacity rising from 0 to 1 over the scalars' range (serial runs only).</Documentation>
      </ProxyProperty>
      <DoubleVectorProperty name="ScalarOpacityUnitDistance" command="SetScalarOpacityUnitDistance"
                            number_of_elements="1" default_values="1.0">
        <DoubleRangeDomain name="range" min="1e-12"/>
        <Documentation>Attenuation = opacity / unit distance (vtkUnstructuredGridLinearRayIntegrator's); positive.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Size" command="SetSize" number_of_elements="2" default_values="512 512">
        <IntRangeDomain name="range" min="1 1" max="16384 16384"/>
        <Documentation>Image width and height in pixels.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfRenderers" command="SetNumberOfRenderers" number_of_elements="1"
                         default_values="1">
        <IntRangeDomain name="range" min="1" max="4096"/>
        <Documentation>Simulated renderer boards within a process (each MPI rank is one board).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PartitionMethod" command="SetPartitionMethod" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="kd-tree"/>
          <Entry value="1" text="Slabs"/>
        </EnumerationDomain>
      </IntVectorProperty>
      <IntVectorProperty name="PartitionCost" command="SetPartitionCost" number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Cells"/>
          <Entry value="1" text="Projected area"/>
        </EnumerationDomain>
      </IntVectorProperty>
      <IntVectorProperty name="Topology" command="SetNetworkTopology" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Sequential send"/>
          <Entry value="1" text="Linear chain"/>
          <Entry value="2" text="Binary tree"/>
          <Entry value="3" text="Binary swap"/>
          <Entry value="4" text="Direct send"/>
        </EnumerationDomain>
        <Documentation>The composition network the layers go through.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SortMethod" command="SetSortMethod" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic"/>
          <Entry value="1" text="Circumscribing sphere"/>
          <Entry value="2" text="Topological"/>
          <Entry value="3" text="Centroid"/>
        </EnumerationDomain>
      </IntVectorProperty>
      <DoubleVectorProperty name="CameraPosition" command="SetCameraPosition" number_of_elements="3"
                            default_values="0 0 1"/>
      <DoubleVectorProperty name="CameraFocalPoint" command="SetCameraFocalPoint" number_of_elements="3"
                            default_values="0 0 0"/>
      <DoubleVectorProperty name="CameraViewUp" command="SetCameraViewUp" number_of_elements="3"
                            default_values="0 1 0"/>
      <DoubleVectorProperty name="CameraViewAngle" command="SetCameraViewAngle" number_of_elements="1"
                            default_values="30"/>
      <IntVectorProperty name="CameraParallelProjection" command="SetCameraParallelProjection"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <DoubleVectorProperty name="CameraParallelScale" command="SetCameraParallelScale" number_of_elements="1"
                            default_values="1"/>
      <IntVectorProperty name="FitCamera" command="SetFitCamera" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Fit the camera to the data (as Reset Camera does), keeping its direction: on by default, so
        that applying the filter shows the data; off to use the camera vectors as given.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ReuseUnchangedView" command="SetReuseUnchangedView" number_of_elements="1"
                         default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>While the view stays the same (camera, size, sort, data), reuse the last frame's projection,
        visibility order and tiles: editing the maps then redoes only the scan conversion and the integrals. The
        image is the same either way.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="TetFlow"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="TetFlowPartition" class="vtkObjectSpacePartitioner" label="TetFlow Partition">
      <Documentation short_help="Cuts the mesh into renderer-board regions (kd-tree or slabs).">
        The paper's object-space partition: R box regions, cells replicated into every region they touch,
        balanced by cells or by projected area. Output: one block per region with its box and cost.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
        </DataTypeDomain>
      </InputProperty>
      <IntVectorProperty name="NumberOfRenderers" command="SetNumberOfRegions" number_of_elements="1"
                         default_values="4">
        <IntRangeDomain name="range" min="1" max="4096"/>
      </IntVectorProperty>
      <IntVectorProperty name="Method" command="SetMethod" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="kd-tree"/>
          <Entry value="1" text="Slabs"/>
        </EnumerationDomain>
      </IntVectorProperty>
      <IntVectorProperty name="CostModel" command="SetCostModel" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Cells"/>
          <Entry value="1" text="Projected area"/>
        </EnumerationDomain>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="TetFlow"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="TetFlowTetGen" class="vtkTetGenTetrahedralizer" label="TetFlow TetGen">
      <Documentation short_help="Meshes a closed surface into quality tetrahedra with TetGen.">
        A closed, non-self-intersecting triangulated surface to a quality tetrahedral mesh (TetGen's
        library): maximum volume, radius-edge ratio, surface preservation; point data carried linearly.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
      </InputProperty>
      <DoubleVectorProperty name="MaximumVolume" command="SetMaximumVolume" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Largest tetrahedron volume; 0 for none.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RadiusEdgeRatio" command="SetRadiusEdgeRatio" number_of_elements="1"
                            default_values="2">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Largest radius-edge ratio (quality), above 1 (TetGen's refinement does not end at 1 or less); 0 for no quality refinement.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PreserveSurface" command="SetPreserveSurface" number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <IntVectorProperty name="MaximumSteinerPoints" command="SetMaximumSteinerPoints" number_of_elements="1"
                         default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>The most points TetGen may add; 0 for what memory holds. A mesh that reaches the limit before its bounds are met is an error.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="TetFlow"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="TetFlowCGALDelaunay" class="vtkCGALDelaunayTetrahedralizer"
                 label="TetFlow CGAL Delaunay">
      <Documentation short_help="The Delaunay tetrahedralization of the input's points (CGAL).">
        The exact Delaunay tetrahedralization of the points of any point set (CGAL), point data passed
        through.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet"/>
        </DataTypeDomain>
      </InputProperty>
      <Hints>
        <ShowInMenu category="TetFlow"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
