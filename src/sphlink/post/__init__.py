"""Post-processing of run folders (DualSPHysics' ComputeForces, FloatingInfo, IsoSurface, PartVTK and FlowTool,
and plots): functions over the files a run writes, used by the ``sphlink`` commands and importable for notebooks.
"""
