// Reads every named field of render_layout.h's RenderFrame through GLSL's std140 layout and
// writes them out as raw 32-bit words in declaration order, then decodes one record of each kind
// from u_records with render_layout.h's trillium_*_record functions, so a test can compare both
// with what C++ reads by the same names (tests/runtime/render/render_layout_test.cpp).
#version 450 core
layout(local_size_x = 1) in;

#include "render_layout.h"

layout(std140, binding = TRILLIUM_RENDER_UBO_FRAME) uniform TrilliumRenderFrame { RenderFrame frame; };
layout(std430, binding = TRILLIUM_RENDER_BINDING_RECORDS) readonly buffer Records {
  uvec4 records[];
};
layout(std430, binding = TRILLIUM_RENDER_BINDING_WORDS) writeonly buffer Out { uint words[]; } out_;

uint at = 0u;
void put(float v) { out_.words[at++] = floatBitsToUint(v); }
void put(uint v) { out_.words[at++] = v; }
void put(vec3 v) { put(v.x); put(v.y); put(v.z); }
void put(vec4 v) { put(v.x); put(v.y); put(v.z); put(v.w); }

void main() {
  put(frame.camera_position);
  put(frame.camera_forward);
  put(frame.camera_right);
  put(frame.camera_up);
  put(frame.image);
  put(frame.env_rotation0);
  put(frame.env_rotation1);
  put(frame.env_rotation2);
  put(frame.light);
  put(frame.target.ssaa);
  put(frame.target.width);
  put(frame.target.height);
  put(frame.target.normal_maps);
  put(frame.mode.shading);
  put(frame.mode.table_interpolate);
  put(frame.mode.texel_bilinear);
  put(frame.mode.background);
  put(frame.budget.band_limit);
  put(frame.budget.node_cap);
  put(frame.budget.paper_level);
  put(frame.budget.v_level);
  put(frame.table.grid);
  put(frame.table.dim0);
  put(frame.table.dim1);
  put(frame.table.dim2);
  put(frame.table_layout.samples);
  put(frame.table_layout.stride);
  put(frame.table_layout.base);
  put(frame.table_layout.unused);
  put(frame.hopf.root_edges);
  put(frame.hopf.inner);
  put(frame.hopf.leaf_corners);
  put(frame.hopf.vertex_frames);
  put(frame.records_a.primitives);
  put(frame.records_a.materials);
  put(frame.records_a.material_lobes);
  put(frame.records_a.lobes);
  put(frame.records_b.atlases);
  put(frame.records_b.weight_textures);
  put(frame.records_b.normal_maps);
  put(frame.records_b.rho_items);
  put(frame.words_a.rho_nodes);
  put(frame.words_a.atlas_count);
  put(frame.words_a.lobe_models);
  put(frame.words_a.exact_lobes);

  PrimitiveRecord p = trillium_primitive_record(records[0]);
  put(p.material);
  put(p.atlas);
  put(p.flags);
  put(p.normal_map);
  MaterialRecord m = trillium_material_record(records[1]);
  put(m.first_lobe);
  put(m.lobe_count);
  put(m.weight_texture);
  MaterialLobeRecord ml = trillium_material_lobe_record(records[2]);
  put(ml.lobe);
  put(ml.weight);
  LobeRecord l = trillium_lobe_record(records[3]);
  put(l.first_rho_item);
  put(l.view_resolution);
  put(l.energy_base);
  put(l.albedo_samples);
  AtlasRecord a = trillium_atlas_record(records[4]);
  put(a.width);
  put(a.height);
  put(a.item_map);
  put(a.items);
  WeightTextureRecord w = trillium_weight_texture_record(records[5]);
  put(w.width);
  put(w.height);
  put(w.lobe_count);
  put(w.texels);
  NormalMapRecord n = trillium_normal_map_record(records[6]);
  put(n.width);
  put(n.height);
  put(n.texels);
  put(n.scale);
  RhoItemRecord h = trillium_rho_item_record(records[7]);
  put(h.roots);
  put(h.first_entry);
  put(h.entry_count);
  put(h.coefficients);
  put(trillium_lobe_model_known(records[8]) ? 1u : 0u);
}
