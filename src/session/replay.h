// Replaying a session's operation list on a volume: the one place where operations (from `siv segment`,
// a session file, or the viewer) turn into region growing and segmentation edits, in order.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "segment/edit_history.h"
#include "segment/region_grow.h"
#include "segment/segmentation.h"
#include "session/session.h"
#include "volume/volume.h"

namespace siv {

// The buffers one replay reuses from operation to operation (so repeated grows do not fault in pages),
// where its report lines go, and the undo history the edits are pushed to (optional).
struct ReplayContext {
  GrowWorkspace workspace;
  Region region;
  std::function<void(const std::string&)> report;  // one line per operation, for people; may be empty
  EditHistory* history = nullptr;
};

// The growing parameters a GrowOp asks for (throws InputError naming `where` if it names neither a
// tolerance nor a range).
GrowParams grow_params(const GrowOp& op, const std::string& where);

// Applies one operation. Throws InputError naming `file` and `where` ("operations[3]" or a command-line
// option) for an unknown segment, a seed outside the volume, a bad parameter.
void apply_operation(const Operation& op, const Volume& volume, Segmentation& segmentation, ReplayContext& context,
                     const std::filesystem::path& file, const std::string& where);

// Applies every operation in order; errors name `file` and "operations[i]". Finds segments through one
// SegmentIndex for the whole list, so a list costs O(operations) but for the grows' and deletes' voxels and
// set_parent's walk up a hierarchy (a call of apply_operation per operation scans the table each time).
void apply_operations(const std::vector<Operation>& ops, const Volume& volume, Segmentation& segmentation,
                      ReplayContext& context, const std::filesystem::path& file);

}  // namespace siv
