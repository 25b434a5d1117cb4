// Parsing and checking scripts.
#include "script.h"

#include <array>
#include <cmath>
#include <sstream>

#include "camera/camera.h"
#include "core/error.h"
#include "style_edit.h"
#include "transfer_function.h"

namespace siv::viewer {
namespace {

enum class Arg { Word, Number, OnOff, Axis, View, Preset, Projection, PickMode, Quality, Rest };

struct Syntax {
  const char* name;
  std::vector<Arg> args;
  std::size_t optional = 0;  // how many of the last args may be left out
  const char* help;
};

const std::vector<Syntax>& table() {
  using A = Arg;
  static const std::vector<Syntax> t = {
      {"load", {A::Rest}, 0, "load PATH                open a volume (any format siv reads)"},
      {"open-seg", {A::Rest}, 0, "open-seg PATH            open a segmentation (.seg.nrrd or labelmap) of the volume"},
      {"open-session", {A::Rest}, 0, "open-session PATH        open a session (volume, segmentation, camera)"},
      {"size", {A::Number, A::Number}, 0, "size W H                 resize the window to W x H px"},
      {"view", {A::View}, 0, "view NAME                camera preset: anterior posterior left right superior inferior"},
      {"rotate", {A::Axis, A::Number}, 0, "rotate x|y|z DEG         turn the volume about a camera axis (x right, y down, z into the screen)"},
      {"zoom", {A::Number}, 0, "zoom F                   magnify by F (> 1 closer)"},
      {"pan", {A::Number, A::Number}, 0, "pan DX DY                move the picture by DX DY px"},
      {"projection", {A::Projection}, 0, "projection orthographic|perspective"},
      {"preset", {A::Preset}, 0, "preset bone|soft-tissue|ramps   classification preset (CT windows)"},
      {"alpha-power", {A::Word}, 0, "alpha-power E|off        opacity = V^E instead of the opacity graph"},
      {"pick", {A::PickMode, A::Number}, 1, "pick entry|opacity [T]   seed at the clipped volume's entry point, or the first voxel with opacity >= T"},
      {"click", {A::Number, A::Number}, 0, "click X Y                pick the seed under view pixel (X, Y), top-left origin"},
      {"seed", {A::Number, A::Number, A::Number}, 0, "seed I J K               set the seed voxel directly"},
      {"tolerance", {A::Number}, 0, "tolerance T              grow within +-T of the seed's value (volume units, HU)"},
      {"range", {A::Number, A::Number}, 0, "range LO HI              grow over LO..HI instead"},
      {"connectivity", {A::Number}, 0, "connectivity 6|26"},
      {"new-segment", {A::Rest}, 0, "new-segment NAME         create an empty segment and make it current"},
      {"select", {A::Rest}, 0, "select NAME              make a segment current"},
      {"grow", {}, 0, "grow                     grow from the seed and add the region to the current segment"},
      {"grow-new", {A::Rest}, 0, "grow-new NAME            grow from the seed into a new segment NAME"},
      {"remove", {}, 0, "remove                   grow from the seed and take the region out of the current segment"},
      {"label", {A::Number}, 0, "label N                  interest label of the current segment (1..5)"},
      {"colour", {A::Number, A::Number, A::Number, A::Number}, 1, "colour R G B [A]         colour of the current segment, 0..1"},
      {"parent", {A::Rest}, 0, "parent NAME|none         parent of the current segment"},
      {"hide", {A::Rest}, 0, "hide NAME                hide a segment's colour"},
      {"show", {A::Rest}, 0, "show NAME                show it again"},
      {"clip", {A::OnOff}, 0, "clip on|off              the clipping plane (starts facing the viewer through the centre)"},
      {"clip-normal", {A::Number, A::Number, A::Number}, 0, "clip-normal NX NY NZ     plane normal, world LPS; the side it points to is hidden"},
      {"clip-offset", {A::Number}, 0, "clip-offset MM           move the plane along its normal from the volume's centre"},
      {"clip-rotate", {A::Axis, A::Number}, 0, "clip-rotate x|y|z DEG    turn the plane about a camera axis"},
      {"clip-grow", {A::OnOff}, 0, "clip-grow on|off         the plane also truncates growing"},
      {"segments", {A::OnOff}, 0, "segments on|off          show segment colours"},
      {"box", {A::OnOff}, 0, "box on|off               the bounding box"},
      {"lighting", {A::OnOff}, 0, "lighting on|off          shade the volume by its gradient (a light fixed to the camera)"},
      {"ui", {A::OnOff}, 0, "ui on|off                the panels (scripted runs start with them off)"},
      {"quality", {A::Quality}, 0, "quality full|moving      draw as when still, or as while dragging"},
      {"speed", {A::Number, A::Number, A::Number}, 0, "speed SCALE MOVING FULL      while moving: target 1/SCALE, slices MOVING voxels apart; still: FULL apart"},
      {"undo", {}, 0, "undo"},
      {"redo", {}, 0, "redo"},
      {"save-seg", {A::Rest}, 0, "save-seg PATH            write the segmentation (.seg.nrrd)"},
      {"save-session", {A::Rest}, 0, "save-session PATH        write the session with the camera (and PATH's .seg.nrrd)"},
      {"screenshot", {A::Rest}, 0, "screenshot PATH          write the view (no panels) as PNG"},
      {"screenshot-window", {A::Rest}, 0, "screenshot-window PATH   write the whole window, panels included"},
      {"benchmark-rotate", {A::Number}, 0, "benchmark-rotate N       N frames of rotation as while dragging, then one full frame; prints timings"},
      {"echo", {A::Rest}, 0, "echo TEXT                print TEXT"},
      // Illustration mode (issue 10).
      {"mode", {A::Word}, 0, "mode segment|illustrate  switch modes; illustrate renders a preview in the background"},
      {"style", {A::Rest}, 0, "style NAME|PATH          load a style preset or file"},
      {"technique", {A::Number, A::Word, A::OnOff}, 0, "technique N T on|off     switch technique T (shading outline copperplate hatching stipple) for label N"},
      {"set", {A::Word, A::Word}, 0, "set KEY VALUE            set a style key (light.theta_deg 40, labels.1.copperplate.spacing_mm 0.6)"},
      {"light", {A::Number, A::Number}, 0, "light THETA PHI          the light's direction, degrees (style.light)"},
      {"frame", {A::OnOff}, 0, "frame on|off             the illustration frames the drawn segments (on) or keeps the view's zoom"},
      {"preview-size", {A::Number}, 0, "preview-size PX          the preview G-buffer's longer side (default 512)"},
      {"wait", {}, 0, "wait                     until the background work is done (fails if it failed)"},
      {"panel", {A::Rest}, 0, "panel TITLE              show an intermediate image (Final, Labels, Light, Blurred light, Edges, ...)"},
      {"export", {A::Rest}, 0, "export PATH [force]      render at the style's size and write PDF/SVG/PS/EPS/PNG (waits)"},
      {"save-style", {A::Rest}, 0, "save-style PATH [force]  write the style file"},
      {"gallery", {A::Number}, 1, "gallery [N]              make N (9) most different variations of the style (waits)"},
      {"adopt", {A::Number}, 0, "adopt K                  take gallery picture K as the style"},
      {"benchmark-illustration", {}, 0, "benchmark-illustration   time from a parameter change to the new final image, per technique"},
  };
  return t;
}

bool is_number(const std::string& w) {
  std::istringstream s(w);
  double v = 0;
  s >> v;
  return s && s.eof() && std::isfinite(v);
}

void check_arg(Arg a, const std::string& w, const std::filesystem::path& file, const std::string& where) {
  const auto fail = [&](const std::string& what) { throw InputError(file, where, "expected " + what + ", found \"" + w + "\""); };
  switch (a) {
    case Arg::Number: if (!is_number(w)) fail("a number"); break;
    case Arg::OnOff: if (w != "on" && w != "off") fail("on or off"); break;
    case Arg::Axis: if (w != "x" && w != "y" && w != "z") fail("x, y or z"); break;
    case Arg::View: if (!view_from_name(w)) fail("a view (anterior, posterior, left, right, superior, inferior)"); break;
    case Arg::Preset: if (!preset_from_name(w)) fail("bone, soft-tissue or ramps"); break;
    case Arg::Projection: if (w != "orthographic" && w != "perspective") fail("orthographic or perspective"); break;
    case Arg::PickMode: if (w != "entry" && w != "opacity") fail("entry or opacity"); break;
    case Arg::Quality: if (w != "full" && w != "moving") fail("full or moving"); break;
    case Arg::Word: case Arg::Rest: break;
  }
}

}  // namespace

std::vector<ScriptCommand> parse_script(const std::string& text, const std::filesystem::path& file) {
  std::vector<ScriptCommand> out;
  std::istringstream in(text);
  std::string raw;
  int n = 0;
  while (std::getline(in, raw)) {
    ++n;
    if (const auto hash = raw.find('#'); hash != std::string::npos) raw.resize(hash);
    std::istringstream words(raw);
    ScriptCommand c;
    c.line = n;
    if (!(words >> c.name)) continue;
    const std::string where = "line " + std::to_string(n);
    const Syntax* syntax = nullptr;
    for (const Syntax& s : table())
      if (c.name == s.name) syntax = &s;
    if (!syntax) throw InputError(file, where, "unknown command \"" + c.name + "\" (siv-viewer --script-help lists them)");
    if (!syntax->args.empty() && syntax->args.back() == Arg::Rest) {
      std::string rest;
      std::getline(words, rest);
      const auto b = rest.find_first_not_of(" \t"), e = rest.find_last_not_of(" \t\r");
      if (b == std::string::npos) throw InputError(file, where, c.name + ": missing argument (" + syntax->help + ")");
      c.args.push_back(rest.substr(b, e - b + 1));
    } else {
      std::string w;
      while (words >> w) c.args.push_back(w);
      if (c.args.size() > syntax->args.size() || c.args.size() + syntax->optional < syntax->args.size())
        throw InputError(file, where, c.name + ": takes " + std::to_string(syntax->args.size() - syntax->optional) +
                                          (syntax->optional ? "-" + std::to_string(syntax->args.size()) : "") + " arguments, found " +
                                          std::to_string(c.args.size()) + " (usage: " + syntax->help + ")");
      for (std::size_t i = 0; i < c.args.size(); ++i) check_arg(syntax->args[i], c.args[i], file, where);
      if (c.name == "alpha-power" && c.args[0] != "off" && !(is_number(c.args[0]) && std::stod(c.args[0]) > 0))
        throw InputError(file, where, "alpha-power: expected an exponent > 0 or off, found \"" + c.args[0] + "\"");
      if (c.name == "connectivity" && c.args[0] != "6" && c.args[0] != "26")
        throw InputError(file, where, "connectivity: expected 6 or 26, found \"" + c.args[0] + "\"");
      if (c.name == "tolerance" && std::stod(c.args[0]) < 0) throw InputError(file, where, "tolerance: must be >= 0");
      if (c.name == "mode" && c.args[0] != "segment" && c.args[0] != "illustrate")
        throw InputError(file, where, "mode: expected segment or illustrate, found \"" + c.args[0] + "\"");
      if (c.name == "technique" && !technique_from_key(c.args[1]))
        throw InputError(file, where, "technique: expected shading, outline, copperplate, hatching or stipple, found \"" + c.args[1] + "\"");
      if (c.name == "preview-size" && (std::stod(c.args[0]) < 16 || std::stod(c.args[0]) > 4096))
        throw InputError(file, where, "preview-size: must lie in 16..4096");
      if ((c.name == "gallery" && !c.args.empty() && (std::stod(c.args[0]) < 1 || std::stod(c.args[0]) > 64)) ||
          (c.name == "adopt" && std::stod(c.args[0]) < 1))
        throw InputError(file, where, c.name + ": out of range");
      if ((c.name == "size") && (std::stod(c.args[0]) < 16 || std::stod(c.args[1]) < 16 || std::stod(c.args[0]) > 8192 || std::stod(c.args[1]) > 8192))
        throw InputError(file, where, "size: W and H must lie in 16..8192");
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::string script_help() {
  std::string s = "Script commands (one per line; # starts a comment):\n";
  for (const Syntax& t : table()) s += std::string("  ") + t.help + "\n";
  return s;
}

double script_number(const ScriptCommand& c, std::size_t i) { return std::stod(c.args.at(i)); }
bool script_on(const ScriptCommand& c, std::size_t i) { return c.args.at(i) == "on"; }

}  // namespace siv::viewer
