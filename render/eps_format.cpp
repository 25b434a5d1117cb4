// EPS: the PostScript writer with Cairo's EPS mode, whose %%BoundingBox is the extent of what was drawn
// (the whole page when the paper is painted).
#include "render/formats.h"

namespace siv::render {

std::vector<std::byte> render_eps(const Drawing& d, const RenderOptions& o) { return render_postscript(d, o, true); }

}  // namespace siv::render
