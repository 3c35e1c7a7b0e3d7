#include "tests/simulate/vtk_xml_reader.hpp"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <charconv>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>

namespace longjump::test {
namespace {

using Document = std::unique_ptr<xmlDoc, decltype(&xmlFreeDoc)>;

Document parse(const std::filesystem::path& path) {
  // NONET: a VTK file needs nothing from outside; HUGE: a large frame's arrays are long text nodes.
  Document doc(xmlReadFile(path.c_str(), nullptr, XML_PARSE_NONET | XML_PARSE_HUGE), &xmlFreeDoc);
  if (!doc) throw std::runtime_error(path.string() + ": not well-formed XML");
  return doc;
}

std::string_view name_of(const xmlNode* node) {
  return reinterpret_cast<const char*>(node->name);
}

std::optional<std::string> attribute(const xmlNode* node, const char* name) {
  xmlChar* value = xmlGetProp(node, reinterpret_cast<const xmlChar*>(name));
  if (value == nullptr) return std::nullopt;
  std::string text(reinterpret_cast<const char*>(value));
  xmlFree(value);
  return text;
}

std::string required(const xmlNode* node, const char* name) {
  auto value = attribute(node, name);
  if (!value) {
    throw std::runtime_error("<" + std::string(name_of(node)) + "> has no attribute " + name);
  }
  return *value;
}

std::size_t to_count(const std::string& text, const char* what) {
  std::size_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size())
    throw std::runtime_error(std::string(what) + "=\"" + text + "\" is not a count");
  return v;
}

std::vector<const xmlNode*> children(const xmlNode* parent, std::string_view name) {
  std::vector<const xmlNode*> found;
  for (const xmlNode* c = parent->children; c != nullptr; c = c->next) {
    if (c->type == XML_ELEMENT_NODE && name_of(c) == name) found.push_back(c);
  }
  return found;
}

const xmlNode* only_child(const xmlNode* parent, std::string_view name) {
  const auto found = children(parent, name);
  if (found.size() != 1) {
    throw std::runtime_error("<" + std::string(name_of(parent)) + "> has " +
                             std::to_string(found.size()) + " <" + std::string(name) +
                             ">, not one");
  }
  return found.front();
}

const xmlNode* root_of_type(const Document& doc, const std::string& type) {
  const xmlNode* root = xmlDocGetRootElement(doc.get());
  if (root == nullptr || name_of(root) != "VTKFile") throw std::runtime_error("no <VTKFile> root");
  if (required(root, "type") != type)
    throw std::runtime_error("VTKFile type=\"" + required(root, "type") + "\", not " + type);
  return root;
}

VtkArray read_array(const xmlNode* node) {
  if (const auto format = attribute(node, "format"); format != "ascii") {
    throw std::runtime_error("DataArray format=\"" + format.value_or("") + "\" is not ascii");
  }
  VtkArray array;
  if (const auto n = attribute(node, "NumberOfComponents"))
    array.components = static_cast<int>(to_count(*n, "NumberOfComponents"));
  if (array.components < 1) throw std::runtime_error("DataArray with no component");
  xmlChar* content = xmlNodeGetContent(node);
  const std::string text(content == nullptr ? "" : reinterpret_cast<const char*>(content));
  xmlFree(content);
  const char* at = text.data();
  const char* const end = text.data() + text.size();
  while (true) {
    while (at != end && (*at == ' ' || *at == '\n' || *at == '\t' || *at == '\r')) ++at;
    if (at == end) break;
    double v = 0;
    const auto [next, ec] = std::from_chars(at, end, v);
    if (ec != std::errc()) throw std::runtime_error("DataArray holds a value that is no number");
    array.values.push_back(v);
    at = next;
  }
  if (array.values.size() % static_cast<std::size_t>(array.components) != 0) {
    throw std::runtime_error("DataArray of " + std::to_string(array.values.size()) +
                             " values is no whole number of " + std::to_string(array.components) +
                             "-component tuples");
  }
  return array;
}

std::map<std::string, VtkArray> named_arrays(const xmlNode* parent) {
  std::map<std::string, VtkArray> arrays;
  for (const xmlNode* a : children(parent, "DataArray"))
    arrays[required(a, "Name")] = read_array(a);
  return arrays;
}

}  // namespace

VtkPolyData read_vtp(const std::filesystem::path& path) {
  try {
    const Document doc = parse(path);
    const xmlNode* piece =
        only_child(only_child(root_of_type(doc, "PolyData"), "PolyData"), "Piece");
    VtkPolyData data;
    data.number_of_points = to_count(required(piece, "NumberOfPoints"), "NumberOfPoints");
    data.number_of_verts =
        to_count(attribute(piece, "NumberOfVerts").value_or("0"), "NumberOfVerts");
    data.points = read_array(only_child(only_child(piece, "Points"), "DataArray"));
    if (data.points.components != 3) throw std::runtime_error("Points are not 3-component");
    if (const auto point_data = children(piece, "PointData"); !point_data.empty())
      data.point_data = named_arrays(point_data.front());
    if (const auto verts = children(piece, "Verts"); !verts.empty())
      data.verts = named_arrays(verts.front());
    return data;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

std::vector<PvdDataSet> read_pvd(const std::filesystem::path& path) {
  try {
    const Document doc = parse(path);
    std::vector<PvdDataSet> sets;
    for (const xmlNode* d :
         children(only_child(root_of_type(doc, "Collection"), "Collection"), "DataSet")) {
      const std::string t = required(d, "timestep");
      double timestep = 0;
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), timestep);
      if (ec != std::errc() || end != t.data() + t.size())
        throw std::runtime_error("timestep=\"" + t + "\" is not a number");
      sets.push_back({timestep, required(d, "file")});
    }
    return sets;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

}  // namespace longjump::test
