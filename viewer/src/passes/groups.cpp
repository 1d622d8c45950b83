#include "passes/groups.h"

#include "interface.h"

namespace meadow::view {

void GroupDrawer::draw(gl::StateCache& state, uint64_t& draw_calls, const DrawList& list,
                       std::optional<pack::AlphaMode> only, GLuint program, const PipelineDesc& desc,
                       uint64_t settle_every, BaseTexture base) {
  glUseProgram(program);
  glBindBuffer(GL_DRAW_INDIRECT_BUFFER, list.indirect_buffer());
  for (const DrawList::Group& g : list.groups()) {
    if (only && g.mode != *only) continue;
    const GpuPack& p = *g.pack;
    PipelineDesc d = desc;
    if (p.materials[g.material].flags & pack::kMaterialDoubleSided) d.cull = CullMode::None;
    state.apply(resolve(d));
    const GpuGeometry& geo = p.geometries.at(g.geometry);
    glBindVertexArray(geo.vao.id());
    glVertexArrayVertexBuffer(geo.vao.id(), 1, list.instance_buffer(), 0, sizeof(InstanceRecord));
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, MEADOW_SSBO_BATCHES, p.batch_data.id());
    glBindBufferRange(GL_UNIFORM_BUFFER, MEADOW_UBO_MATERIAL, p.material_data.id(),
                      GLintptr(g.material) * p.material_stride, sizeof(MaterialUniforms));
    const GpuTexture* tex = p.base_texture(g.material);
    GLuint texture = white_;
    if (tex) texture = base == BaseTexture::Alpha && tex->mask.id() != 0 ? tex->mask.id() : tex->tex.id();
    state.bind_texture(MEADOW_TEX_BASE, texture);
    if (g.triangles >= settle_every) settle();  // a large group is binned on its own
    glMultiDrawElementsIndirect(GL_TRIANGLES, geo.index_type,
                                reinterpret_cast<const void*>(g.first_command * sizeof(DrawCommand)),
                                GLsizei(g.command_count), 0);
    ++draw_calls;
    unsettled_triangles_ += g.triangles;
    if (unsettled_triangles_ >= settle_every) settle();
  }
}

// A software rasterizer bins the triangles it is given (each one's set-up, and a command in
// every tile it covers) until something makes it draw them, and queues such scenes: llvmpipe
// held some 24 MB of bins at once in the default scene's first frame (the camera's passes all
// go to one framebuffer, so they make one scene), more than the packs' textures and buffers in
// the GL (8.6 MB). Waiting for what was binned once about kSettleTriangles have been (the
// camera's passes, the sky occluder), and before and after a group that large, or after each
// shadow cascade, bounds that to about two such groups' bins: the process's peak at 960x540
// went from 153 to 130 MB. It costs some frame time there (a scene has a cost of its own, and
// the binning no longer overlaps the drawing: the tour's waypoints took 6% longer), paid only
// on a software rasterizer: a GPU keeps its queue, where a wait would idle it. There, a pass's
// CPU time in the stats includes the waits: most of its drawing.
void GroupDrawer::settle() {
  if (!software_ || unsettled_triangles_ == 0) return;
  glFinish();
  unsettled_triangles_ = 0;
  if (on_settle_) on_settle_();
}

}  // namespace meadow::view
