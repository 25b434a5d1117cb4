// Session files: round trips of every operation, paths relative to the session's folder, and errors that
// name the JSON path of the problem.
#include <catch2/catch.hpp>
#include <fstream>

#include "core/error.h"
#include "io/file_io.h"
#include "session/session.h"
#include "support/test_paths.h"

using namespace siv;

namespace {

void write_text(const std::filesystem::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

Session make_example(const std::filesystem::path& dir) {
  Session s;
  s.volume = dir / "data" / "ct.nrrd";
  s.segmentation = dir / "ct.seg.nrrd";
  GrowOp g;
  g.seed = {120, 88, 40};
  g.tolerance = 150;
  g.segment = "skull";
  g.mode = GrowMode::New;
  s.operations.push_back(g);
  GrowOp g2;
  g2.seed = {3, 4, 5};
  g2.range = std::array<double, 2>{-200.5, 300};
  g2.connectivity = 26;
  g2.clip = ClipPlane{Eigen::Vector3d(0, 0.6, 0.8), -12.25};
  g2.segment = "skull";
  g2.mode = GrowMode::Remove;
  s.operations.push_back(g2);
  s.operations.push_back(CreateSegmentOp{"jaw", Rgba{0.1f, 0.2f, 0.3f, 0.75f}, 2, "skull"});
  s.operations.push_back(CreateSegmentOp{"soft tissue", std::nullopt, 3, ""});
  s.operations.push_back(SetLabelOp{"jaw", 5});
  s.operations.push_back(SetColourOp{"jaw", Rgba{1, 0.5f, 0, 1}});
  s.operations.push_back(RenameOp{"jaw", "mandible"});
  s.operations.push_back(SetParentOp{"mandible", ""});
  s.operations.push_back(DeleteSegmentOp{"soft tissue"});
  s.camera = nlohmann::json{{"projection", "orthographic"}, {"extent_mm", 250.5}, {"rotation", {1, 0, 0, 0}}};
  s.style = nlohmann::json{{"labels", {{"3", {{"outline", true}}}}}};
  return s;
}

std::string field_of_error(const std::filesystem::path& p) {
  try {
    read_session(p);
  } catch (const InputError& e) {
    CHECK(e.file() == p);
    return e.field();
  }
  return "(no error)";
}

std::string with_operation(const std::string& op) {
  return R"({"format": "siv-session", "version": 1, "volume": "ct.nrrd", "operations": [)" + op + "]}";
}

}  // namespace

TEST_CASE("Session round trip keeps every operation, the camera and the style", "[session]") {
  const auto dir = test::scratch_dir("session_round_trip");
  const Session s = make_example(dir);
  write_session(s, dir / "s.siv.json");
  const Session back = read_session(dir / "s.siv.json");
  CHECK(back.volume == s.volume);
  CHECK(back.segmentation == s.segmentation);
  REQUIRE(back.operations.size() == s.operations.size());
  for (std::size_t i = 0; i < s.operations.size(); ++i) {
    INFO("operation " << i << " " << operation_name(s.operations[i]));
    CHECK(back.operations[i] == s.operations[i]);
  }
  CHECK(back.camera == s.camera);
  CHECK(back.style == s.style);
  CHECK(back == s);
  CHECK(to_string(s.operations[4]) == R"({"op":"set_label","segment":"jaw","interest_label":5})");

  // The text: the header first, keys in a fixed order, floats as typed, a trailing newline.
  const std::string text = read_text_file(dir / "s.siv.json");
  CHECK(text.rfind("{\n  \"format\": \"siv-session\",\n  \"version\": 1,\n  \"volume\": \"data/ct.nrrd\",\n"
                   "  \"segmentation\": \"ct.seg.nrrd\",\n  \"operations\": [\n    {\n      \"op\": \"grow\",\n",
                   0) == 0);
  CHECK(text.find("\"colour\": [\n        0.1,\n        0.2,\n        0.3,\n        0.75\n      ]") != std::string::npos);
  CHECK(text.back() == '\n');
  CHECK(session_json_text(back, dir) == text);  // stable
}

TEST_CASE("Session paths are relative to the session's folder inside it, absolute outside", "[session]") {
  const auto dir = test::scratch_dir("session_paths");
  std::filesystem::create_directories(dir / "work");
  Session s;
  s.volume = dir / "scans" / "ct.nrrd";  // outside the session's folder
  s.segmentation = dir / "work" / "seg" / "ct.seg.nrrd";
  write_session(s, dir / "work" / "s.json");
  const std::string text = read_text_file(dir / "work" / "s.json");
  CHECK(text.find("\"volume\": \"" + (dir / "scans" / "ct.nrrd").lexically_normal().generic_string() + "\"") != std::string::npos);
  CHECK(text.find("\"segmentation\": \"seg/ct.seg.nrrd\"") != std::string::npos);
  CHECK(text.find("\"operations\": []") != std::string::npos);
  CHECK(text.find("\"camera\": null") != std::string::npos);
  const Session back = read_session(dir / "work" / "s.json");
  CHECK(back.volume == s.volume);
  CHECK(back.segmentation == s.segmentation);

  // Hand-written relative paths, also climbing out, are joined to the session's folder.
  write_text(dir / "work" / "h.json",
             R"({"format": "siv-session", "version": 1, "volume": "../scans/./ct.nrrd", "segmentation": ""})");
  const Session h = read_session(dir / "work" / "h.json");
  CHECK(h.volume == (dir / "scans" / "ct.nrrd").lexically_normal());
  CHECK(h.segmentation.empty());
  CHECK(h.operations.empty());
  CHECK(h.camera.is_null());
}

TEST_CASE("Session errors name the JSON path of the problem", "[session]") {
  const auto dir = test::scratch_dir("session_errors");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {with_operation(R"({"op": "set_label", "segment": "a", "interest_label": 2, "tolerance": 3})"), "operations[0].tolerance"},
      {with_operation(R"({"op": "rename", "segment": "a", "name": "b"}, {"op": "set_label", "segment": "a", "interest_label": "two"})"),
       "operations[1].interest_label"},
      {with_operation(R"({"op": "set_label", "segment": "a", "interest_label": 0})"), "operations[0].interest_label"},
      {with_operation(R"({"op": "set_label", "segment": "a", "interest_label": 2.0})"), "operations[0].interest_label"},
      {with_operation(R"({"op": "grow", "segment": "a", "tolerance": 3})"), "operations[0].seed"},
      {with_operation(R"({"op": "grow", "seed": [1, 2], "segment": "a", "tolerance": 3})"), "operations[0].seed"},
      {with_operation(R"({"op": "grow", "seed": [1, -2, 3], "segment": "a", "tolerance": 3})"), "operations[0].seed[1]"},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "a"})"), "operations[0].tolerance"},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "a", "tolerance": -1})"), "operations[0].tolerance"},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "a", "tolerance": "1"})"), "operations[0].tolerance"},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "a", "tolerance": 1, "range": [0, 1]})"), "operations[0].range"},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "a", "range": [5, 1]})"), "operations[0].range"},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "a", "tolerance": 1, "connectivity": 18})"),
       "operations[0].connectivity"},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "a", "tolerance": 1, "mode": "merge"})"), "operations[0].mode"},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "a", "tolerance": 1, "clip": {"normal": [0, 0, 0], "d": 1}})"),
       "operations[0].clip.normal"},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "a", "tolerance": 1, "clip": {"normal": [0, 0, 1]}})"),
       "operations[0].clip.d"},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "a", "tolerance": 1, "clip": {"normal": [0, 0, 1], "d": 1, "e": 2}})"),
       "operations[0].clip.e"},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "", "tolerance": 1})"), "operations[0].segment"},
      {with_operation(R"({"op": "create_segment", "name": "a", "colour": [0, 0, 1.5]})"), "operations[0].colour[2]"},
      {with_operation(R"({"op": "create_segment", "name": "a", "colour": [0, 0]})"), "operations[0].colour"},
      {with_operation(R"({"op": "create_segment", "name": "a\nb"})"), "operations[0].name"},
      {with_operation(R"({"op": "set_colour", "segment": "a", "colour": null})"), "operations[0].colour"},
      {with_operation(R"({"op": "paint", "segment": "a"})"), "operations[0].op"},
      {with_operation(R"({"segment": "a"})"), "operations[0].op"},
      {with_operation(R"(["grow"])"), "operations[0]"},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "seed": [1, 2, 3], "segment": "a", "tolerance": 1})"), "operations[0].seed"},
      {R"({"format": "siv-session", "version": 2, "volume": "ct.nrrd"})", "version"},
      {R"({"format": "siv-sessions", "version": 1, "volume": "ct.nrrd"})", "format"},
      {R"({"version": 1, "volume": "ct.nrrd"})", "format"},
      {R"({"format": "siv-session", "version": 1})", "volume"},
      {R"({"format": "siv-session", "version": 1, "volume": 3})", "volume"},
      {R"({"format": "siv-session", "version": 1, "volume": "ct.nrrd", "cameras": {}})", "cameras"},
      {R"({"format": "siv-session", "version": 1, "volume": "ct.nrrd", "camera": 5})", "camera"},
      {R"({"format": "siv-session", "version": 1, "volume": "ct.nrrd", "style": 5})", "style"},
      {R"({"format": "siv-session", "version": 1, "volume": "ct.nrrd", "operations": {}})", "operations"},
      {R"({"format": "siv-session", "version": 1, "volume": "ct.nrrd", "style": {"a": 1, "a": 2}})", "style.a"},
      {R"([1, 2])", ""},
      {R"({"format": "siv-session", "version": 1, "volume": "ct.nrrd",)", ""},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "a", "tolerance": NaN})"), ""},
      {with_operation(R"({"op": "grow", "seed": [1, 2, 3], "segment": "a", "tolerance": 1e999})"), "operations[0].tolerance"},
  };
  int n = 0;
  for (const auto& [text, field] : cases) {
    INFO(text);
    const auto p = dir / ("bad" + std::to_string(n++) + ".json");
    write_text(p, text);
    CHECK(field_of_error(p) == field);
  }
  write_text(dir / "syntax.json", "{\n  \"format\": \"siv-session\",\n  \"version\": 1,\n  \"volume\": \"ct.nrrd\"\n  \"x\": 1\n}");
  CHECK_THROWS_WITH(read_session(dir / "syntax.json"), Catch::Contains("not valid JSON") && Catch::Contains("line 5"));
}

TEST_CASE("Writing a session refuses values the reader would refuse, and leaves no file", "[session]") {
  const auto dir = test::scratch_dir("session_write_errors");
  Session s = make_example(dir);
  std::get<GrowOp>(s.operations[0]).tolerance = std::nan("");
  try {
    write_session(s, dir / "s.json");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.field() == "operations[0].tolerance");
  }
  s = make_example(dir);
  std::get<GrowOp>(s.operations[1]).connectivity = 8;
  CHECK_THROWS_AS(write_session(s, dir / "s.json"), InputError);
  s = make_example(dir);
  std::get<CreateSegmentOp>(s.operations[2]).interest_label = 0;
  CHECK_THROWS_AS(write_session(s, dir / "s.json"), InputError);
  s = make_example(dir);
  s.camera = 3;
  CHECK_THROWS_AS(write_session(s, dir / "s.json"), InputError);
  s = make_example(dir);
  s.volume.clear();
  CHECK_THROWS_AS(write_session(s, dir / "s.json"), InputError);
  CHECK(test::list_dir(dir).empty());
}
