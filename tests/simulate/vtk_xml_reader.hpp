// A reader of the VTK XML files that `simulate` writes, written from VTK's "XML File Formats"
// (PolyData with ascii DataArrays) and ParaView's PVD collection, parsing the XML with libxml2 (a
// Debian package) rather than by hand, so that a file an XML parser refuses fails the test.
//
// Must never: accept what ParaView would not read: a root other than VTKFile of the expected type,
// a DataArray whose value count is not a whole number of tuples, or a format it cannot read.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace longjump::test {

struct VtkArray {
  int components = 1;
  std::vector<double> values;  // components per tuple
  std::size_t tuples() const { return values.size() / static_cast<std::size_t>(components); }
};

struct VtkPolyData {
  std::size_t number_of_points = 0;  // the Piece's attributes
  std::size_t number_of_verts = 0;
  VtkArray points;
  std::map<std::string, VtkArray> point_data;  // by Name
  std::map<std::string, VtkArray> verts;       // connectivity, offsets
};

struct PvdDataSet {
  double timestep_s = 0;
  std::string file;
};

/// Throws std::runtime_error with the reason when the file is not such PolyData.
VtkPolyData read_vtp(const std::filesystem::path& path);
/// The DataSet elements of a Collection, in file order; throws std::runtime_error.
std::vector<PvdDataSet> read_pvd(const std::filesystem::path& path);

}  // namespace longjump::test
