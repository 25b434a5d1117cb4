// `siv convert`: read a volume in one format, write it in another.
#include <iostream>

#include "commands.h"
#include "cli_files.h"
#include "core/error.h"
#include "io/output_transaction.h"
#include "io/text_fields.h"
#include "volume_options.h"

namespace siv::cli {
namespace {

struct ConvertArgs {
  std::string input, output;
  VolumeInputOptions in;
  std::string encoding = "gzip";
  int gzip_level = 6;
  bool raw_metaimage = false;
  bool force = false;
};

NrrdEncoding parse_encoding(const std::string& text) {
  const std::string e = to_lower(text);
  if (e == "raw") return NrrdEncoding::Raw;
  if (e == "gzip" || e == "gz") return NrrdEncoding::Gzip;
  if (e == "bzip2" || e == "bz2") return NrrdEncoding::Bzip2;
  if (e == "ascii" || e == "text") return NrrdEncoding::Ascii;
  if (e == "hex") return NrrdEncoding::Hex;
  throw InputError("", "--encoding", "unknown encoding \"" + text + "\" (raw gzip bzip2 ascii hex)");
}

int run_convert(const ConvertArgs& args) {
  const std::filesystem::path out(args.output);
  OutputTransaction tx(args.force);
  if (detect_volume_format(out) != VolumeFormat::SliceSequence) tx.add_output(out, "OUTPUT");
  if (detect_volume_format(out) == VolumeFormat::SliceSequence && !args.force) {
    std::vector<std::filesystem::path> existing;
    try {
      existing = list_slice_files(out, {});
    } catch (const InputError&) {
      // no slices of that name yet
    }
    if (!existing.empty())
      throw InputError(out, "", std::to_string(existing.size()) + " slices of this name exist already (" +
                                    existing.front().filename().string() + ", ...); pass --force to overwrite them");
  }
  VolumeWriteParams wp;
  wp.nrrd.encoding = parse_encoding(args.encoding);
  wp.nrrd.gzip_level = args.gzip_level;
  wp.compress = !args.raw_metaimage;
  // Check the output name before the (possibly long) read.
  if (!detect_volume_format(out) || *detect_volume_format(out) == VolumeFormat::Raw)
    throw InputError(out, "format", "cannot tell the output format from the name (.nrrd .nhdr .nii .nii.gz .hdr .mha .mhd, or slice_%03d.png)");
  const Volume v = read_volume(args.input, make_read_params(args.in));
 write_volume(v, out, wp);
  const auto written = tx.commit();
  if (written.size() > 8)
    std::cout << "wrote " << written.size() << " files: " << written.front().string() << " .. "
              << written.back().string() << "\n";
  else
    print_written(written);
  std::cout << "volume " << out.string() << " (" << to_string(v.size()) << ", " << long_name(v.type()) << ")\n";
  return 0;
}

}  // namespace

void add_convert_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand("convert", "Convert a volume to another format (chosen by the output name)");
  cmd->add_option("INPUT", args->input, "Volume file, slice folder or slice pattern")->required();
  cmd->add_option("OUTPUT", args->output, "Output: .nrrd .nhdr .nii .nii.gz .hdr .mha .mhd, or a %03d .png pattern")
      ->required();
  cmd->add_option("--encoding", args->encoding, "NRRD data encoding: gzip (default), raw, bzip2, ascii, hex");
  cmd->add_option("--gzip-level", args->gzip_level, "gzip level 1 (fast) .. 9 (small), default 6");
  cmd->add_flag("--uncompressed", args->raw_metaimage, "Write MetaImage data uncompressed");
  cmd->add_flag("-f,--force", args->force, "Overwrite OUTPUT if it exists");
  add_volume_input_options(*cmd, args->in);
  cmd->footer(
      "Examples:\n"
      "  siv convert scan.nii.gz scan.nrrd\n"
      "  siv convert scan.raw scan.nrrd --raw-size 512,512,300 --raw-type u16 --raw-endian big\n"
      "  siv convert share/sample/cranium.nrrd 'slices/cranium_%03d.png'   # u8/u16 volumes only");
  cmd->callback([args, &action] { action = [args] { return run_convert(*args); }; });
}

}  // namespace siv::cli
