#include "format/container/draco_codec.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <draco/attributes/attribute_quantization_transform.h>
#include <draco/compression/attributes/normal_compression_utils.h>
#include <draco/compression/config/compression_shared.h>
#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/mesh/mesh.h>

namespace trillium::format {
namespace {

// Snaps values to exactly what Draco's quantization of them decodes to, by running Draco's own
// transform (the one its encoder applies, with parameters computed from the same values).
void snap(float* values, size_t count, int comps, int bits) {
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::GENERIC, nullptr, static_cast<uint8_t>(comps),
          draco::DT_FLOAT32, false, sizeof(float) * comps, 0);
  draco::PointAttribute source(ga);
  source.SetIdentityMapping();
  source.Reset(count);
  for (size_t i = 0; i < count; ++i) {
    source.SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)),
                             values + i * comps);
  }
  draco::AttributeQuantizationTransform transform;
  if (!transform.ComputeParameters(source, bits)) {
    throw std::invalid_argument("Draco refuses " + std::to_string(bits) + " quantization bits");
  }
  std::unique_ptr<draco::PointAttribute> quantized =
      transform.InitTransformedAttribute(source, static_cast<int>(count));
  draco::PointAttribute decoded(ga);
  decoded.SetIdentityMapping();
  decoded.Reset(count);
  if (!transform.TransformAttribute(source, {}, quantized.get()) ||
      !transform.InverseTransformAttribute(*quantized, &decoded)) {
    throw std::runtime_error("Draco quantization failed");
  }
  for (size_t i = 0; i < count; ++i) {
    decoded.GetValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)), values + i * comps);
  }
}

draco::OctahedronToolBox octahedron(int bits) {
  draco::OctahedronToolBox box;
  if (!box.SetQuantizationBits(bits)) {
    throw std::invalid_argument("normal quantization bits must be 2..30");
  }
  return box;
}

void snap_normals(std::vector<glm::vec3>& normals, int bits) {
  const draco::OctahedronToolBox box = octahedron(bits);
  for (glm::vec3& n : normals) {
    float v[3] = {n.x, n.y, n.z};
    int32_t s, t;
    box.FloatVectorToQuantizedOctahedralCoords(v, &s, &t);
    box.QuantizedOctahedralCoordsToUnitVector(s, t, v);
    n = {v[0], v[1], v[2]};
  }
}

template <class V>
float* floats(std::vector<V>& v) {
  return v.empty() ? nullptr : &v[0][0];
}
template <class V>
const float* floats(const std::vector<V>& v) {
  return v.empty() ? nullptr : &v[0][0];
}

void check_bits(int bits, const char* what) {
  if (bits < 1 || bits > 24) {
    throw std::invalid_argument(std::string(what) + " quantization bits must be 1..24");
  }
}

template <class V>
void check_finite(const std::vector<V>& v, const char* what) {
  for (const V& x : v) {
    for (int c = 0; c < V::length(); ++c) {
      if (!std::isfinite(x[c])) throw std::invalid_argument(std::string("non-finite ") + what);
    }
  }
}

void check_primitive(const Primitive& p) {
  const size_t n = p.positions.size();
  if (n == 0) throw std::invalid_argument("primitive '" + p.name + "' has no vertices");
  auto same = [&](size_t m, const char* what, bool optional) {
    if (m != n && !(optional && m == 0)) {
      throw std::invalid_argument("primitive '" + p.name + "': " + std::to_string(m) + " " + what +
                                  " for " + std::to_string(n) + " positions");
    }
  };
  same(p.normals.size(), "normals", false);
  same(p.atlas_uv.size(), "atlas texcoords", false);
  same(p.frame_tangent.size(), "frame tangents", false);
  same(p.uv0.size(), "texcoords", true);
  same(p.tangents.size(), "tangents", true);
  check_finite(p.positions, "position");
  check_finite(p.normals, "normal");
  check_finite(p.atlas_uv, "atlas texcoord");
  check_finite(p.frame_tangent, "frame tangent");
  check_finite(p.uv0, "texcoord");
  check_finite(p.tangents, "tangent");
  if (p.indices.empty() || p.indices.size() % 3 != 0) {
    throw std::invalid_argument("primitive '" + p.name + "': " + std::to_string(p.indices.size()) +
                                " indices is not a positive multiple of 3");
  }
  for (size_t f = 0; f < p.indices.size(); f += 3) {
    const uint32_t a = p.indices[f], b = p.indices[f + 1], c = p.indices[f + 2];
    if (a >= n || b >= n || c >= n) {
      throw std::invalid_argument("primitive '" + p.name + "': triangle " + std::to_string(f / 3) +
                                  " has a vertex index beyond " + std::to_string(n));
    }
    if (a == b || b == c || a == c) {
      throw std::invalid_argument("primitive '" + p.name + "': triangle " + std::to_string(f / 3) +
                                  " repeats a vertex");
    }
  }
}

int add_attribute(draco::Mesh& mesh, draco::GeometryAttribute::Type type, int comps,
                  const float* data, size_t n) {
  draco::GeometryAttribute ga;
  ga.Init(type, nullptr, static_cast<uint8_t>(comps), draco::DT_FLOAT32, false,
          sizeof(float) * comps, 0);
  auto pa = std::make_unique<draco::PointAttribute>(ga);
  pa->SetIdentityMapping();
  pa->Reset(n);
  for (size_t i = 0; i < n; ++i) {
    pa->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)), data + i * comps);
  }
  const int id = mesh.AddAttribute(std::move(pa));
  mesh.attribute(id)->set_unique_id(static_cast<uint32_t>(id));
  return id;
}

template <class V>
bool read_attribute(const draco::Mesh& mesh, int unique_id, const char* semantic,
                    std::vector<V>* out, std::string* reason) {
  const draco::PointAttribute* a = mesh.GetAttributeByUniqueId(static_cast<uint32_t>(unique_id));
  constexpr int comps = V::length();
  if (!a) {
    *reason = std::string("no Draco attribute ") + std::to_string(unique_id) + " for " + semantic;
    return false;
  }
  if (a->num_components() != comps || a->data_type() != draco::DT_FLOAT32) {
    *reason = std::string(semantic) + ": Draco attribute has " +
              std::to_string(a->num_components()) + " components of data type " +
              std::to_string(a->data_type()) + ", expected " + std::to_string(comps) + " float32";
    return false;
  }
  const uint32_t n = mesh.num_points();
  out->resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    float v[4];
    if (!a->ConvertValue<float>(a->mapped_index(draco::PointIndex(i)), comps, v)) {
      *reason = std::string(semantic) + ": Draco attribute value unreadable";
      return false;
    }
    for (int c = 0; c < comps; ++c) {
      if (!std::isfinite(v[c])) {
        *reason =
            std::string(semantic) + ": non-finite decoded value at vertex " + std::to_string(i);
        return false;
      }
      (*out)[i][c] = v[c];
    }
  }
  return true;
}

// Checks the primitive and drops the vertices no triangle uses (Draco drops them too, and
// computes its quantization over the rest), keeping the order of the others.
Primitive prepare(const Primitive& in, const DracoSettings& s) {
  check_primitive(in);
  check_bits(s.position_bits, "position");
  check_bits(s.uv0_bits, "texcoord");
  check_bits(s.atlas_bits, "atlas texcoord");
  check_bits(s.tangent_bits, "tangent");
  std::vector<uint32_t> remap(in.positions.size(), UINT32_MAX);
  for (uint32_t v : in.indices) remap[v] = 0;
  uint32_t kept = 0;
  for (uint32_t& r : remap) {
    if (r == 0) r = kept++;
  }
  Primitive p = in;
  p.draco.clear();
  if (kept == in.positions.size()) return p;
  auto compact = [&](auto& v) {
    if (v.empty()) return;
    for (size_t i = 0; i < remap.size(); ++i) {
      if (remap[i] != UINT32_MAX) v[remap[i]] = v[i];
    }
    v.resize(kept);
  };
  compact(p.positions);
  compact(p.normals);
  compact(p.atlas_uv);
  compact(p.frame_tangent);
  compact(p.uv0);
  compact(p.tangents);
  for (uint32_t& v : p.indices) v = remap[v];
  return p;
}

}  // namespace

std::string atlas_semantic(const Primitive& p) {
  return p.uv0.empty() ? "TEXCOORD_0" : "TEXCOORD_1";
}

Primitive quantize_geometry(const Primitive& in, const DracoSettings& s) {
  Primitive p = prepare(in, s);
  const size_t n = p.positions.size();
  auto apply = [&](float* data, int comps, int bits) {
    if (data) snap(data, n, comps, bits);
  };
  apply(floats(p.positions), 3, s.position_bits);
  apply(floats(p.uv0), 2, s.uv0_bits);
  apply(floats(p.atlas_uv), 2, s.atlas_bits);
  apply(floats(p.tangents), 4, s.tangent_bits);
  apply(floats(p.frame_tangent), 4, s.tangent_bits);
  snap_normals(p.normals, s.normal_bits);
  return p;
}

DracoPayload encode_draco(const Primitive& in, const DracoSettings& s) {
  const Primitive p = prepare(in, s);
  const size_t n = p.positions.size();
  draco::Mesh mesh;
  mesh.set_num_points(static_cast<uint32_t>(n));
  for (size_t f = 0; f < p.indices.size(); f += 3) {
    mesh.AddFace({draco::PointIndex(p.indices[f]), draco::PointIndex(p.indices[f + 1]),
                  draco::PointIndex(p.indices[f + 2])});
  }
  DracoPayload out;
  auto add = [&](const std::string& semantic, draco::GeometryAttribute::Type type, int comps,
                 const float* data) {
    const int id = add_attribute(mesh, type, comps, data, n);
    out.attributes[semantic] = id;
    return id;
  };
  const int position_id =
      add("POSITION", draco::GeometryAttribute::POSITION, 3, floats(p.positions));
  const int normal_id = add("NORMAL", draco::GeometryAttribute::NORMAL, 3, floats(p.normals));
  const int uv0_id =
      p.uv0.empty() ? -1 : add("TEXCOORD_0", draco::GeometryAttribute::TEX_COORD, 2, floats(p.uv0));
  const int atlas_id =
      add(atlas_semantic(p), draco::GeometryAttribute::TEX_COORD, 2, floats(p.atlas_uv));
  const int tangent_id =
      p.tangents.empty() ? -1
                         : add("TANGENT", draco::GeometryAttribute::GENERIC, 4, floats(p.tangents));
  const int frame_id =
      add(kFrameTangentSemantic, draco::GeometryAttribute::GENERIC, 4, floats(p.frame_tangent));

  draco::ExpertEncoder encoder(mesh);
  encoder.SetSpeedOptions(s.encoding_speed, s.decoding_speed);
  encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  // Draco quantizes the original values with the parameters it computes from them, exactly as
  // quantize_geometry() snaps them (the snapped values would give parameters that differ in the
  // last bit, so they are not what is encoded).
  encoder.SetAttributeQuantization(position_id, s.position_bits);
  encoder.SetAttributeQuantization(normal_id, s.normal_bits);
  if (uv0_id >= 0) encoder.SetAttributeQuantization(uv0_id, s.uv0_bits);
  encoder.SetAttributeQuantization(atlas_id, s.atlas_bits);
  if (tangent_id >= 0) encoder.SetAttributeQuantization(tangent_id, s.tangent_bits);
  encoder.SetAttributeQuantization(frame_id, s.tangent_bits);
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeToBuffer(&buffer);
  if (!status.ok()) {
    throw std::runtime_error("Draco could not encode primitive '" + p.name +
                             "': " + status.error_msg_string());
  }
  out.bytes.assign(buffer.data(), buffer.data() + buffer.size());
  return out;
}

bool decode_draco(std::span<const uint8_t> payload, const std::map<std::string, int>& attributes,
                  const std::string& atlas, Primitive* out, std::string* reason,
                  uint64_t max_vertices, uint64_t max_triangles) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(payload.data()), payload.size());
  auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok() || type.value() != draco::TRIANGULAR_MESH) {
    *reason = type.ok() ? "the payload is not a triangle mesh" : type.status().error_msg_string();
    return false;
  }
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok() || !decoded.value()) {
    *reason = decoded.ok() ? "no mesh" : decoded.status().error_msg_string();
    return false;
  }
  const draco::Mesh& mesh = *decoded.value();
  if (mesh.num_points() == 0 || mesh.num_points() > max_vertices) {
    *reason = std::to_string(mesh.num_points()) + " vertices (1.." + std::to_string(max_vertices) +
              " allowed)";
    return false;
  }
  if (mesh.num_faces() == 0 || mesh.num_faces() > max_triangles) {
    *reason = std::to_string(mesh.num_faces()) + " triangles (1.." + std::to_string(max_triangles) +
              " allowed)";
    return false;
  }
  auto id = [&](const std::string& semantic, bool required, int* value) {
    const auto it = attributes.find(semantic);
    if (it == attributes.end()) {
      if (required) *reason = "the Draco extension maps no attribute to " + semantic;
      return !required;
    }
    *value = it->second;
    return true;
  };
  int pos = -1, nrm = -1, atl = -1, ftan = -1, uv0 = -1, tan = -1;
  if (!id("POSITION", true, &pos) || !id("NORMAL", true, &nrm) || !id(atlas, true, &atl) ||
      !id(kFrameTangentSemantic, true, &ftan)) {
    return false;
  }
  const bool has_uv0 = atlas != "TEXCOORD_0" && attributes.count("TEXCOORD_0");
  if (has_uv0) id("TEXCOORD_0", false, &uv0);
  id("TANGENT", false, &tan);
  if (!read_attribute(mesh, pos, "POSITION", &out->positions, reason) ||
      !read_attribute(mesh, nrm, "NORMAL", &out->normals, reason) ||
      !read_attribute(mesh, atl, atlas.c_str(), &out->atlas_uv, reason) ||
      !read_attribute(mesh, ftan, kFrameTangentSemantic, &out->frame_tangent, reason)) {
    return false;
  }
  out->uv0.clear();
  out->tangents.clear();
  if (uv0 >= 0 && !read_attribute(mesh, uv0, "TEXCOORD_0", &out->uv0, reason)) return false;
  if (tan >= 0 && !read_attribute(mesh, tan, "TANGENT", &out->tangents, reason)) return false;
  out->indices.resize(size_t{mesh.num_faces()} * 3);
  for (uint32_t f = 0; f < mesh.num_faces(); ++f) {
    const auto& face = mesh.face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = face[k].value();
      if (v >= mesh.num_points()) {
        *reason = "triangle " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                  " of " + std::to_string(mesh.num_points());
        return false;
      }
      out->indices[size_t{f} * 3 + k] = v;
    }
  }
  return true;
}

}  // namespace trillium::format
