// Sand snapshots as VTK XML files for ParaView: one PolyData file (.vtp) per frame, a point per
// disk at its centre (z = 0) with point data `radius` (m) and `velocity` (m/s, 3 components, z =
// 0) and a vertex cell per point (ParaView's representations draw cells, not bare points), and a
// ParaView data collection (.pvd) that lists the frames with their times, so that ParaView opens
// the landing as a time series. Formats: VTK's "XML File Formats" (PolyData, ascii DataArrays) and
// ParaView's PVD collection as its vtkPVDReader reads it.
//
// Written by hand, not with VTK's vtkXMLPolyDataWriter: Debian 12's libvtk9-dev pulls in 249
// packages and 645 MB (a JDK, MPI, Qt, GDAL, ...) for these few lines of XML (README.md,
// "Dependencies").
//
// Must never: drop or reorder disks (point i is disk i of the snapshot), or round a value (numbers
// are written as the shortest text that reads back to the same double).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "worker/sim/sand_pit.hpp"

namespace longjump {

std::string format_vtp(const sim::SandSnapshot& snapshot);
void write_vtp(const std::filesystem::path& path, const sim::SandSnapshot& snapshot);

struct PvdEntry {
  double timestep_s = 0;
  std::string file;  // relative to the .pvd's folder, '/'-separated, no XML special characters
};

/// Throws std::invalid_argument on a file name that would need XML escaping.
std::string format_pvd(const std::vector<PvdEntry>& entries);
void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries);

}  // namespace longjump
