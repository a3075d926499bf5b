// The output contract of `shadelab render` (and of the viewer's screenshots): color.exr, aov.exr,
// color.png, scene.json, timings.json, written into a staged folder that appears whole or not at all.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gpu/context.h"
#include "io/output_dir.h"
#include "render/renderer.h"
#include "render/reports.h"
#include "scene/prepared_scene.h"
#include "scene/scene.h"

namespace io {

extern const std::vector<std::string> render_output_names;

render::RunInfo run_info(const gpu::Context& ctx, bool validated);

// color.png's exposure: `exposure`, or where it is none, auto exposure from the image
// (auto_exposure), as `render --exposure auto` and the viewer's E key choose.
double png_exposure(const render::Frame& frame, std::optional<double> exposure);

// Writes `frame` of the prepared scene (lights as rendered) into `out` and commits it. Nothing is
// written when the image holds NaN/Inf or the device reported validation errors.
// `sampled`: the frame's check against the exact image on sampled pixels, where one was made.
void write_render_output(OutputDir& out, const scene::PreparedScene& prepared, const render::Frame& frame,
                         const render::RunInfo& run, double exposure, const render::SampledCheck* sampled = nullptr);

}  // namespace io
