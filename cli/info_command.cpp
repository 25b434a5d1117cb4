// `siv info`: a volume's size, type, geometry, value range and a coarse histogram.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "volume/volume.h"
#include "volume_options.h"

namespace siv::cli {
namespace {

struct InfoArgs {
  std::string volume = SIV_DEFAULT_VOLUME;
  VolumeInputOptions input;
  int bins = 16;
};

std::string format_value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

int run_info(const InfoArgs& args) {
  const VolumeReadParams params = make_read_params(args.input);
  const auto format = params.raw ? std::optional<VolumeFormat>(VolumeFormat::Raw) : detect_volume_format(args.volume);
  if (format == VolumeFormat::Dicom) {
    // A DICOM folder: its series first; the volume only when the choice is clear.
    const auto series = list_dicom_series(args.volume);
    std::cout << "file:      " << args.volume << " (DICOM, " << series.size() << " series)\n"
              << describe_dicom_series(series);
    if (series.size() > 1 && params.dicom.series.empty()) {
      std::cout << "pick a series with --series NUMBER or --series UID to see its volume\n";
      return 0;
    }
  }
  const Volume v = read_volume(args.volume, params);
  const ValueRange range = value_range(v);
  if (format == VolumeFormat::Dicom)
    std::cout << "series:    " << (params.dicom.series.empty() ? "the only one" : params.dicom.series) << "\n";
  else
    std::cout << "file:      " << args.volume << (format ? " (" + std::string(to_string(*format)) + ")" : "") << "\n";
  std::cout << describe(v);
  const std::string unit = v.unit.empty() ? "" : " " + v.unit;
  std::cout << "range:     " << format_value(range.min) << " .. " << format_value(range.max) << unit;
  if (range.nan_count || range.infinite_count) {
    std::cout << " of the finite samples (";
    if (range.nan_count) std::cout << range.nan_count << " NaN" << (range.infinite_count ? ", " : "");
    if (range.infinite_count) std::cout << range.infinite_count << " infinite";
    std::cout << " not counted)";
  }
  std::cout << "\n";
  if (args.bins < 1 || args.bins > 1000) throw InputError("", "--bins", "must lie in 1..1000");
  const auto counts = histogram(v, range, args.bins);
  std::int64_t peak = 1;
  for (const auto c : counts) peak = std::max(peak, c);
  std::cout << "histogram: " << args.bins << " bins, bar length ~ log(count)\n";
  // max - min of finite floats can overflow to inf: step by halves then.
  const double width = std::isfinite(range.max - range.min) ? (range.max - range.min) / args.bins
                                                              : (range.max / 2 - range.min / 2) / args.bins * 2;
  for (std::size_t b = 0; b < counts.size(); ++b) {
    const double lo = range.min + width * static_cast<double>(b);
    const int bar = counts[b] ? static_cast<int>(std::lround(40.0 * std::log1p(static_cast<double>(counts[b])) /
                                                             std::log1p(static_cast<double>(peak))))
                              : 0;
    char line[160];
    std::snprintf(line, sizeof line, "  %10s .. %-10s %10lld  ", format_value(lo).c_str(),
                  format_value(lo + width).c_str(), static_cast<long long>(counts[b]));
    std::cout << line << std::string(static_cast<std::size_t>(bar), '#') << "\n";
  }
  return 0;
}

}  // namespace

void add_info_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Print a volume's size, type, geometry, value range and histogram");
  cmd->add_option("VOLUME", args->volume,
                  "Volume file, DICOM folder, DICOMDIR or file, slice folder or slice pattern (default: the sample CT)");
  cmd->add_option("--bins", args->bins, "Histogram bins (default 16)");
  add_volume_input_options(*cmd, args->input);
  cmd->footer(
      "Examples:\n"
      "  siv info share/sample/cranium.nrrd\n"
      "  siv info dicom/ --series 2\n"
      "  siv info scan.raw --raw-size 256,256,108 --raw-type i16 --spacing 0.957,0.957,1.5\n"
      "  siv info 'slices/ct_%03d.png' --slices 10:60 --spacing 0.5,0.5,1");
  cmd->callback([args, &action] { action = [args] { return run_info(*args); }; });
}

}  // namespace siv::cli
