// `siv segment`: grow regions from seeds into segments without the viewer, in the order the options are
// given, or replay a session's operation list; write a 3D Slicer .seg.nrrd (or a labelmap with an ITK-SNAP
// label description) and optionally the session that reproduces it.
#include <cmath>
#include <iostream>
#include <map>

#include "cli_files.h"
#include "commands.h"
#include "core/error.h"
#include "io/itksnap_labels.h"
#include "io/seg_nrrd.h"
#include "io/text_fields.h"
#include "io/volume_io.h"
#include "session/replay.h"
#include "volume_options.h"

namespace siv::cli {
namespace {

struct SegmentArgs {
  std::string volume, output, ops_file, session_out, start;
  VolumeInputOptions input;
  int label_count = 5;
  bool force = false;
  // Order-sensitive options; their values are consumed in the order they appear on the command line.
  std::vector<std::string> segment, label, colour, parent, tolerance, range, clip, connectivity, grow, remove;
};

std::vector<double> numbers(const std::string& text, std::size_t count, const std::string& option) {
  std::vector<double> out;
  std::string cur;
  for (char ch : text + ",") {
    if (ch == ',') {
      out.push_back(parse_double(cur, {"", option}));
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (out.size() != count && !(option == "--colour" && out.size() == 3))
    throw InputError("", option, "expected " + std::to_string(count) + " comma-separated numbers, found \"" + text + "\"");
  return out;
}

Index3 seed_of(const std::string& text, const std::string& option) {
  const auto v = numbers(text, 3, option);
  for (double c : v)
    if (c != std::floor(c)) throw InputError("", option, "voxel indices must be whole numbers, found \"" + text + "\"");
  return {static_cast<std::int64_t>(v[0]), static_cast<std::int64_t>(v[1]), static_cast<std::int64_t>(v[2])};
}

// Turns the order-sensitive options into operations: --segment names the current segment (created with
// the --label/--colour/--parent that follow it, before its first grow), the growing options are sticky,
// and each --grow/--remove grows with the options given so far.
std::vector<Operation> command_line_operations(CLI::App& cmd, const SegmentArgs& a, const Segmentation& existing) {
  std::vector<Operation> ops;
  std::map<const CLI::Option*, std::size_t> used;
  auto next = [&](const CLI::Option* o) { return o->results()[used[o]++]; };
  std::string current;
  std::optional<CreateSegmentOp> pending;  // a segment named but not yet created
  GrowOp grow;
  bool has_tolerance = false;
  auto flush = [&] {
    if (pending) ops.emplace_back(*pending);
    pending.reset();
  };
  auto ensure_segment = [&](const std::string& option) {
    if (current.empty()) {
      current = "Segment_1";
      if (!find_segment_by_name(existing, current)) pending = CreateSegmentOp{current, std::nullopt, 3, ""};
    }
    (void)option;
  };
  for (const CLI::Option* o : cmd.parse_order()) {
    const std::string name = o->get_name();
    if (name == "--segment") {
      flush();
      current = next(o);
      if (!find_segment_by_name(existing, current)) {
        bool created = false;
        for (const auto& op : ops)
          if (const auto* c = std::get_if<CreateSegmentOp>(&op); c && c->name == current) created = true;
        if (!created) pending = CreateSegmentOp{current, std::nullopt, 3, ""};
      }
    } else if (name == "--label" || name == "--colour" || name == "--parent") {
      ensure_segment(name);
      const std::string v = next(o);
      if (name == "--label") {
        const auto n = parse_int(v, {"", "--label"});
        if (n < 1 || n > a.label_count)
          throw InputError("", "--label", "interest labels run 1.." + std::to_string(a.label_count) + ", found " + v);
        if (pending) pending->interest_label = static_cast<int>(n);
        else ops.emplace_back(SetLabelOp{current, static_cast<int>(n)});
      } else if (name == "--colour") {
        auto c = numbers(v, 4, "--colour");
        if (c.size() == 3) c.push_back(1);
        const bool bytes = c[0] > 1 || c[1] > 1 || c[2] > 1;  // 0..255 given
        Rgba rgba{};
        for (int i = 0; i < 4; ++i) rgba[static_cast<std::size_t>(i)] = static_cast<float>(bytes && i < 3 ? c[static_cast<std::size_t>(i)] / 255.0 : c[static_cast<std::size_t>(i)]);
        if (pending) pending->colour = rgba;
        else ops.emplace_back(SetColourOp{current, rgba});
      } else {
        if (pending) pending->parent = v;
        else ops.emplace_back(SetParentOp{current, v});
      }
    } else if (name == "--tolerance") {
      const double t = parse_double(next(o), {"", "--tolerance"});
      if (t < 0) throw InputError("", "--tolerance", "must be >= 0");
      grow.tolerance = t;
      grow.range.reset();
      has_tolerance = true;
    } else if (name == "--range") {
      const auto r = numbers(next(o), 2, "--range");
      if (r[0] > r[1]) throw InputError("", "--range", "LO must not exceed HI");
      grow.range = std::array<double, 2>{r[0], r[1]};
      grow.tolerance.reset();
      has_tolerance = true;
    } else if (name == "--clip") {
      const std::string v = next(o);
      if (to_lower(v) == "none") {
        grow.clip.reset();
      } else {
        const auto p = numbers(v, 4, "--clip");
        grow.clip = ClipPlane{Eigen::Vector3d(p[0], p[1], p[2]), p[3]};
      }
    } else if (name == "--connectivity") {
      const auto n = parse_int(next(o), {"", "--connectivity"});
      if (n != 6 && n != 26) throw InputError("", "--connectivity", "must be 6 or 26");
      grow.connectivity = static_cast<int>(n);
    } else if (name == "--grow" || name == "--remove") {
      ensure_segment(name);
      flush();
      if (!has_tolerance) throw InputError("", name, "give --tolerance T or --range LO,HI before the first grow");
      GrowOp g = grow;
      g.seed = seed_of(next(o), name);
      g.segment = current;
      g.mode = name == "--remove" ? GrowMode::Remove : GrowMode::Add;
      ops.emplace_back(g);
    }
  }
  flush();
  return ops;
}


int run_segment(CLI::App& cmd, const SegmentArgs& a) {
  if (a.output.empty()) throw InputError("", "-o", "name the output segmentation (e.g. -o head.seg.nrrd)");
  const std::filesystem::path out(a.output);
  const bool seg_nrrd = ends_with(to_lower(a.output), ".seg.nrrd");
  const bool labelmap = !seg_nrrd && (ends_with(to_lower(a.output), ".nrrd") || ends_with(to_lower(a.output), ".nii") ||
                                      ends_with(to_lower(a.output), ".nii.gz"));
  if (!seg_nrrd && !labelmap)
    throw InputError(out, "-o", "the output must be a .seg.nrrd, or a labelmap .nrrd/.nii/.nii.gz");
  OutputTransaction tx(a.force);
  tx.add_output(out, "-o");
  if (labelmap) tx.add_output(labelmap_description_path(out), "-o");
  if (!a.session_out.empty()) tx.add_output(a.session_out, "--session");

  // The operations: the session's first, then the command line's.
  Session session;
  if (!a.ops_file.empty()) session = read_session(a.ops_file);
  if (!a.volume.empty()) {
    session.volume = std::filesystem::absolute(a.volume);
    session.series = a.input.series;  // a DICOM folder's series travels with it
  }
  if (!a.input.series.empty()) session.series = a.input.series;
  if (session.volume.empty()) throw InputError("", "VOLUME", "name the volume (or give --ops with a session that does)");
  VolumeReadParams volume_params = make_read_params(a.input);
  volume_params.dicom.series = session.series;
  const Volume volume = read_volume(session.volume, volume_params);
  Segmentation seg = make_segmentation(volume);
  if (!a.start.empty()) {
    // Continue from an existing segmentation: it must lie on the volume's grid.
    seg = read_segmentation_file(a.start, volume, make_read_params(a.input).options);
  }
  set_label_count(seg, a.label_count);

  ReplayContext context;
  context.report = [](const std::string& line) { std::cout << line << "\n"; };
  apply_operations(session.operations, volume, seg, context, a.ops_file);
  // The command line's operations see the segments the session made.
  const auto cli_ops = command_line_operations(cmd, a, seg);
  for (std::size_t i = 0; i < cli_ops.size(); ++i)
    apply_operation(cli_ops[i], volume, seg, context, "", "command line operation " + std::to_string(i + 1));
  session.operations.insert(session.operations.end(), cli_ops.begin(), cli_ops.end());
  if (session.operations.empty()) throw InputError("", "--grow", "nothing to do: give --grow X,Y,Z (or --ops FILE)");

  // Write: segmentation first, then the session that names it.
  if (seg_nrrd)
    write_seg_nrrd(seg, out);
  else
    write_labelmap(seg, out, labelmap_description_path(out));
  const auto counts = segment_voxel_counts(seg);
  for (const Segment& s : seg.segments) {
    const auto it = counts.find(s.id);
    std::cout << "segment " << s.id << " \"" << s.name << "\": interest label " << s.interest_label << ", "
              << (it == counts.end() ? 0 : it->second) << " voxels\n";
  }
  if (!a.session_out.empty()) {
    session.segmentation = std::filesystem::absolute(out);
    write_session(session, a.session_out);
  }
  print_written(tx.commit());
  return 0;
}

}  // namespace

void add_segment_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<SegmentArgs>();
  CLI::App* cmd = app.add_subcommand("segment", "Grow regions from seed voxels into segments; write a .seg.nrrd");
  cmd->add_option("VOLUME", a->volume, "The volume to segment (default: the session's, with --ops)");
  cmd->add_option("-o,--output", a->output, "Output: NAME.seg.nrrd (3D Slicer), or a labelmap .nrrd/.nii/.nii.gz "
                                            "(+ NAME_labels.txt, ITK-SNAP's label description)");
  cmd->add_option("--ops", a->ops_file, "Replay the operations of this session file first");
  cmd->add_option("--segmentation", a->start, "Start from this segmentation (.seg.nrrd or a labelmap) of VOLUME");
  cmd->add_option("--session", a->session_out, "Also write the session (volume, segmentation, operations) as JSON");
  cmd->add_option("--labels", a->label_count, "Number of interest labels, 1..N (default 5)");
  cmd->add_flag("-f,--force", a->force, "Overwrite existing output files");
  const std::string seg = "Segments (in order: apply to the segment named last)";
  cmd->add_option("--segment", a->segment, "Name the segment the following options and grows apply to")->group(seg);
  cmd->add_option("--label", a->label, "Interest label of the current segment (1..N; new segments get 3)")->group(seg);
  cmd->add_option("--colour", a->colour, "Colour R,G,B[,A] of the current segment (0..1 or 0..255)")->group(seg);
  cmd->add_option("--parent", a->parent, "Parent segment of the current segment")->group(seg);
  const std::string grow = "Growing (in order: each setting holds for the grows after it)";
  cmd->add_option("--tolerance", a->tolerance, "Accept voxels within +-T of the seed's value (volume units, HU)")->group(grow);
  cmd->add_option("--range", a->range, "Accept voxels with LO <= value <= HI instead")->group(grow);
  cmd->add_option("--clip", a->clip, "Clip plane NX,NY,NZ,D in voxel indices: only n.(x,y,z) <= D grows; 'none' ends it")->group(grow);
  cmd->add_option("--connectivity", a->connectivity, "6 (faces, default) or 26 neighbours")->group(grow);
  cmd->add_option("--grow", a->grow, "Grow from seed voxel X,Y,Z and add the region to the current segment")->group(grow);
  cmd->add_option("--remove", a->remove, "Grow from X,Y,Z and remove the region from the current segment")->group(grow);
  add_volume_input_options(*cmd, a->input);
  cmd->footer(
      "Examples:\n"
      "  siv segment share/sample/cranium.nrrd --segment skull --label 5 --range 300,3100 --grow 64,128,54 \\\n"
      "      -o head.seg.nrrd --session head.json\n"
      "  siv segment --ops head.json -o again.seg.nrrd      # replay: the same file again");
  cmd->callback([a, cmd, &action] { action = [a, cmd] { return run_segment(*cmd, *a); }; });
}

}  // namespace siv::cli
