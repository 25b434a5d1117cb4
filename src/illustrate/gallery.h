// Finding good pictures faster (thesis chapter 7: good images are sparse in parameter space; Marks et al.'s
// Design Galleries): from one style, variations along the parameters that change the picture most, the most
// different of them chosen by their pictures (greedy dispersion), and a contact sheet that shows them with the
// parameters printed under each.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drawing/drawing.h"
#include "style/style.h"

namespace siv {

struct StyleVariant {
  std::string caption;  // what differs from the base, e.g. "copper plate spacing 0.63 mm"; "as given" for the base
  Style style;
};

// The base style first, then one variation per parameter step: the light's direction, and for each technique
// some label draws, its density, weight and tone (shading maximum and threshold; outline widths and waviness;
// copper-plate spacing, tilt and highlight cutoff; hatching spacing, tone and orientation; stipple spacing and
// radius). Every variation draws the same labels with the same G-buffer settings as the base, so one ray cast
// serves them all. The steps are large enough to see (spacing x0.7 and x1.4, light 30 degrees, ...).
std::vector<StyleVariant> style_variants(const Style& base, int label_count);

// Greedy farthest-point selection over equally sized grey images: starts with image 0, then repeatedly takes
// the image whose smallest mean absolute difference to those taken is largest (ties: the lower index). Returns
// min(count, images.size()) indices in the order taken. Throws Error if the images differ in size.
std::vector<std::size_t> pick_most_different(const std::vector<std::vector<std::uint8_t>>& images, std::size_t count);

struct SheetLayout {
  double cell_mm = 60;      // each picture's page is shrunk to fit a cell this wide (and its aspect tall); > 0
  double gap_mm = 5;        // between cells; >= 0
  double margin_mm = 10;    // around the sheet; >= 0
  double caption_pt = 6.5;  // caption font size; > 0
  int columns = 0;          // 0 = ceil(sqrt(cells))
};

// The cells (each a whole Drawing, its page shrunk into the cell) in a grid, each with its caption lines under
// it, on one page sized to fit. Cells must share a polarity (Error otherwise); at least one cell.
Drawing contact_sheet(const std::vector<Drawing>& cells, const std::vector<std::vector<std::string>>& captions,
                      const SheetLayout& layout = {});

}  // namespace siv
