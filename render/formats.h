// The per-format writers, one file each (STYLE.md habit 7); render.cpp holds the table that names them.
// Each validates nothing (render_drawing did) and returns the file's bytes.
#pragma once

#include <cstddef>
#include <vector>

#include "drawing/drawing.h"
#include "render/render.h"

namespace siv::render {

std::vector<std::byte> render_png(const Drawing& drawing, const RenderOptions& options);
std::vector<std::byte> render_pdf(const Drawing& drawing, const RenderOptions& options);
std::vector<std::byte> render_svg(const Drawing& drawing, const RenderOptions& options);
std::vector<std::byte> render_ps(const Drawing& drawing, const RenderOptions& options);
std::vector<std::byte> render_eps(const Drawing& drawing, const RenderOptions& options);

// PS and EPS share everything but the EPS flag (ps_format.cpp).
std::vector<std::byte> render_postscript(const Drawing& drawing, const RenderOptions& options, bool eps);

}  // namespace siv::render
