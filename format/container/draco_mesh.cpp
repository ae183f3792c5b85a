#include "format/container/draco_mesh.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>

namespace trillium::format::draco_mesh {

bool decode(const void* data, size_t size, Mesh* out, std::string* error) {
  draco::DecoderBuffer buffer;
  buffer.Init(static_cast<const char*>(data), size);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) {
    *error = decoded.status().error_msg_string();
    return false;
  }
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  out->points = mesh->num_points();
  out->indices.resize(size_t(mesh->num_faces()) * 3);
  for (uint32_t f = 0; f < mesh->num_faces(); ++f) {
    const draco::Mesh::Face& face = mesh->face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k) out->indices[size_t(f) * 3 + k] = face[k].value();
  }
  out->attributes.clear();
  for (int a = 0; a < mesh->num_attributes(); ++a) {
    const draco::PointAttribute* pa = mesh->attribute(a);
    Mesh::Attribute attr;
    attr.unique_id = pa->unique_id();
    attr.components = pa->num_components();
    attr.values.resize(size_t(out->points) * attr.components);
    for (uint32_t i = 0; i < out->points; ++i) {
      if (!pa->ConvertValue<float>(pa->mapped_index(draco::PointIndex(i)), int8_t(attr.components),
                                   &attr.values[size_t(i) * attr.components])) {
        *error = "attribute " + std::to_string(attr.unique_id) + " cannot be converted to float";
        return false;
      }
    }
    out->attributes.push_back(std::move(attr));
  }
  return true;
}

bool encode(const std::vector<float>& positions, const std::vector<float>& normals,
            const std::vector<float>& uvs, const std::vector<uint32_t>& indices, int position_bits,
            Encoded* out, std::string* error) {
  const size_t faces = indices.size() / 3;
  draco::TriangleSoupMeshBuilder builder;
  builder.Start(int(faces));
  const int pa = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  const int na = normals.empty()
                     ? -1
                     : builder.AddAttribute(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32);
  const int ta =
      uvs.empty() ? -1
                  : builder.AddAttribute(draco::GeometryAttribute::TEX_COORD, 2, draco::DT_FLOAT32);
  for (size_t f = 0; f < faces; ++f) {
    const uint32_t* t = &indices[f * 3];
    const draco::FaceIndex fi{uint32_t(f)};
    builder.SetAttributeValuesForFace(pa, fi, &positions[t[0] * 3], &positions[t[1] * 3],
                                      &positions[t[2] * 3]);
    if (na >= 0)
      builder.SetAttributeValuesForFace(na, fi, &normals[t[0] * 3], &normals[t[1] * 3],
                                        &normals[t[2] * 3]);
    if (ta >= 0)
      builder.SetAttributeValuesForFace(ta, fi, &uvs[t[0] * 2], &uvs[t[1] * 2], &uvs[t[2] * 2]);
  }
  std::unique_ptr<draco::Mesh> mesh = builder.Finalize();
  if (!mesh) {
    *error = "cannot build the mesh";
    return false;
  }
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, position_bits);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, 12);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, 14);
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeMeshToBuffer(*mesh, &buffer);
  if (!status.ok()) {
    *error = status.error_msg_string();
    return false;
  }
  out->bytes.assign(buffer.data(), buffer.size());
  out->position_id = int(mesh->attribute(pa)->unique_id());
  out->normal_id = na >= 0 ? int(mesh->attribute(na)->unique_id()) : -1;
  out->uv_id = ta >= 0 ? int(mesh->attribute(ta)->unique_id()) : -1;
  return true;
}

}  // namespace trillium::format::draco_mesh
