// siv-viewer: the segmentation viewer's command line (DESIGN.md "The viewer"; thesis chapter 5).
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <iostream>

#include "core/error.h"
#include "script.h"
#include "viewer_app.h"

int main(int argc, char** argv) {
  CLI::App app("siv-viewer: look at a volume, cut it open, grow segments, label them, save the session for siv render");
  siv::viewer::ViewerOptions o;
  std::string volume = SIV_DEFAULT_VOLUME, size;
  bool script_help = false, no_autosave = false;
  app.add_option("VOLUME", volume, "The volume to open (default: the sample CT)");
  app.add_option("--segmentation", o.segmentation, "A segmentation of it (.seg.nrrd or labelmap)");
  app.add_option("--session", o.session, "A session file (volume, segmentation, camera) instead");
  app.add_option("--series", o.dicom.series,
                 "The series of a DICOM folder to open: its SeriesNumber or SeriesInstanceUID (`siv info DIR` lists them)");
  app.add_flag("--resample-uneven", o.dicom.resample_uneven,
               "Resample a DICOM series with uneven slice gaps to its finest gap instead of refusing it");
  app.add_option("--script", o.script, "Run this command file without user input, then exit (see --script-help)");
  app.add_option("--screenshot", o.screenshot, "Write the view as PNG after the script (or the first frame), then exit");
  app.add_option("--size", size, "Window size WxH in px (default 1280x800; 800x800 for scripted runs)");
  app.add_option("--autosave-dir", o.autosave_dir, "Folder for the crash-protection autosave (default ~/.cache/siv-viewer)");
  app.add_flag("--no-autosave", no_autosave, "Do not autosave");
  app.add_flag("--script-help", script_help, "List the script commands");
  app.footer(
      "Mouse: left drag rotates (virtual sphere), shift+left or middle drag pans, wheel zooms, a click picks the seed;\n"
      "right drag turns the clipping plane, ctrl+wheel moves it. Keys: Ctrl+Z undo, Ctrl+Shift+Z redo, G grow into the\n"
      "current segment.\n"
      "Examples:\n"
      "  siv-viewer                                   # the sample CT\n"
      "  siv-viewer head.nrrd --segmentation head.seg.nrrd\n"
      "  siv-viewer ct-dicom --series 2                # a DICOM folder of several series\n"
      "  siv-viewer --script run.txt --screenshot out.png");
  CLI11_PARSE(app, argc, argv);
  if (script_help) {
    std::cout << siv::viewer::script_help();
    return 0;
  }
  const bool scripted = !o.script.empty() || !o.screenshot.empty();
  if (o.session.empty()) o.volume = volume;
  if (scripted) {
    o.width = o.height = 800;
    o.show_ui = false;
  }
  if (!size.empty()) {
    int w = 0, h = 0;
    char x = 0;
    std::istringstream s(size);
    if (!(s >> w >> x >> h) || x != 'x' || w < 16 || h < 16 || w > 8192 || h > 8192) {
      std::cerr << "siv-viewer: --size: expected WxH (16..8192), found \"" << size << "\"\n";
      return 2;
    }
    o.width = w;
    o.height = h;
  }
  if (!no_autosave && !scripted && o.autosave_dir.empty()) {
    const char* cache = std::getenv("XDG_CACHE_HOME");
    const char* home = std::getenv("HOME");
    if (cache && *cache) o.autosave_dir = std::filesystem::path(cache) / "siv-viewer";
    else if (home && *home) o.autosave_dir = std::filesystem::path(home) / ".cache" / "siv-viewer";
  }
  if (no_autosave) o.autosave_dir.clear();
  try {
    siv::viewer::ViewerApp viewer(o);
    return viewer.run();
  } catch (const siv::InputError& e) {
    std::cerr << "siv-viewer: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "siv-viewer: " << e.what() << "\n";
    return 1;
  }
}
