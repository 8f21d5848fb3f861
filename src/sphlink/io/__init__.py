"""Writers and readers of sphlink's output files (VTU/VTP/PVD for ParaView, CSV, JSON)."""
