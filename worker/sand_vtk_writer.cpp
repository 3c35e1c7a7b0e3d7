#include "worker/sand_vtk_writer.hpp"

#include <charconv>
#include <fstream>
#include <stdexcept>

namespace longjump {
namespace {

// Shortest round-trip text: a reader gets back exactly the simulated double.
void append_exact(std::string& out, double v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, ec == std::errc() ? end : buffer);
}

// One DataArray of `values`, `components` per tuple; ascii, so that it can be read by eye too.
template <typename Append>
void append_array(std::string& out, const char* type, const char* name, int components,
                  std::size_t tuples, Append append_tuple) {
  out += "        <DataArray type=\"";
  out += type;
  out += '"';
  if (name != nullptr) {
    out += " Name=\"";
    out += name;
    out += '"';
  }
  out += " NumberOfComponents=\"" + std::to_string(components) + "\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < tuples; ++i) {
    out += "          ";
    append_tuple(i);
    out += '\n';
  }
  out += "        </DataArray>\n";
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << text;
  if (!file) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

std::string format_vtp(const sim::SandSnapshot& s) {
  const std::size_t n = s.x.size();
  if (s.y.size() != n || s.radius.size() != n || s.vx.size() != n || s.vy.size() != n) {
    throw std::invalid_argument("sand snapshot at t = " + std::to_string(s.t_s) +
                                " s has columns of different lengths");
  }
  const std::string count = std::to_string(n);
  std::string out = "<?xml version=\"1.0\"?>\n<!-- sand at t_s = ";
  append_exact(out, s.t_s);
  out +=
      " : one point per disk -->\n"
      "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <PolyData>\n"
      "    <Piece NumberOfPoints=\"" +
      count + "\" NumberOfVerts=\"" + count +
      "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  append_array(out, "Float64", "radius", 1, n,
               [&](std::size_t i) { append_exact(out, s.radius[i]); });
  append_array(out, "Float64", "velocity", 3, n, [&](std::size_t i) {
    append_exact(out, s.vx[i]);
    out += ' ';
    append_exact(out, s.vy[i]);
    out += " 0";
  });
  out += "      </PointData>\n      <Points>\n";
  append_array(out, "Float64", nullptr, 3, n, [&](std::size_t i) {
    append_exact(out, s.x[i]);
    out += ' ';
    append_exact(out, s.y[i]);
    out += " 0";
  });
  out += "      </Points>\n      <Verts>\n";
  // Vertex i is point i alone: connectivity i, and the offset of its end, i + 1.
  append_array(out, "Int64", "connectivity", 1, n,
               [&](std::size_t i) { out += std::to_string(i); });
  append_array(out, "Int64", "offsets", 1, n, [&](std::size_t i) { out += std::to_string(i + 1); });
  out += "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

void write_vtp(const std::filesystem::path& path, const sim::SandSnapshot& snapshot) {
  write_file(path, format_vtp(snapshot));
}

std::string format_pvd(const std::vector<PvdEntry>& entries) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const PvdEntry& e : entries) {
    if (e.file.find_first_of("&<>\"'") != std::string::npos) {
      throw std::invalid_argument("pvd entry " + e.file + ": XML special characters");
    }
    out += "    <DataSet timestep=\"";
    append_exact(out, e.timestep_s);
    out += "\" group=\"\" part=\"0\" file=\"" + e.file + "\"/>\n";
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries) {
  write_file(path, format_pvd(entries));
}

}  // namespace longjump
