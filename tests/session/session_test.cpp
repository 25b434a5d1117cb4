// Session files: round trips of every operation, paths relative to the session's folder, and errors that
// name the JSON path of the problem.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>

#include "core/error.h"
#include "core/rng.h"
#include "io/file_io.h"
#include "io/seg_nrrd.h"
#include "session/replay.h"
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

namespace {

// A small volume of a few values, so that grows reach some voxels and not others.
Volume replay_volume() {
  Volume v;
  Array3<std::int16_t> voxels({7, 6, 5}, 0);
  for (std::int64_t i = 0; i < voxels.size().count(); ++i) voxels.data()[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(10 * ((i * 7) % 5));
  v.voxels = std::move(voxels);
  return v;
}

// Random operations over a few names: most name a segment that exists if the ones before succeeded, some
// do not, so that every kind of refusal happens too.
std::vector<Operation> random_operations(Pcg32& rng, int count) {
  std::vector<std::string> names;
  int fresh = 0;
  const auto pick = [&](std::uint32_t n) { return rng.next_u32() % n; };
  const auto any_name = [&]() -> std::string {
    if (names.empty() || pick(40) == 0) return "x" + std::to_string(pick(4));
    return names[pick(static_cast<std::uint32_t>(names.size()))];
  };
  const auto erase_name = [&](const std::string& n) { std::erase(names, n); };
  std::vector<Operation> ops;
  for (int i = 0; i < 3; ++i) {
    names.push_back("n" + std::to_string(fresh++));
    ops.emplace_back(CreateSegmentOp{names.back(), std::nullopt, 3, ""});
  }
  for (int i = 0; i < count; ++i) {
    GrowOp g;
    g.seed = {pick(7), pick(6), pick(5)};
    g.tolerance = pick(3) * 10.0;
    switch (pick(9)) {
      case 0:
      case 1: {
        CreateSegmentOp c{pick(10) == 0 ? any_name() : "n" + std::to_string(fresh++), std::nullopt, 1 + static_cast<int>(pick(5)),
                          pick(3) == 0 ? any_name() : ""};
        names.push_back(c.name);
        ops.emplace_back(c);
        break;
      }
      case 2:
        g.segment = "n" + std::to_string(fresh++);
        g.mode = GrowMode::New;
        names.push_back(g.segment);
        ops.emplace_back(g);
        break;
      case 3:
        g.segment = any_name();
        g.mode = pick(3) == 0 ? GrowMode::Remove : GrowMode::Add;
        ops.emplace_back(g);
        break;
      case 4: ops.emplace_back(SetLabelOp{any_name(), 1 + static_cast<int>(pick(5))}); break;
      case 5: ops.emplace_back(SetColourOp{any_name(), Rgba{0.25f * static_cast<float>(pick(5)), 0.5f, 1, 1}}); break;
      case 6: {
        RenameOp r{any_name(), pick(8) == 0 ? any_name() : "n" + std::to_string(fresh++)};
        erase_name(r.segment);
        names.push_back(r.name);
        ops.emplace_back(r);
        break;
      }
      case 7: ops.emplace_back(SetParentOp{any_name(), pick(3) == 0 ? "" : any_name()}); break;
      default: {
        DeleteSegmentOp d{any_name()};
        erase_name(d.segment);
        ops.emplace_back(d);
      }
    }
  }
  return ops;
}

struct Replayed {
  Segmentation segmentation;
  EditHistory history;
  std::vector<std::string> lines;
  std::string error;  // the field of the InputError that stopped it, and its message
};

// Replays `ops` through apply_operations (one SegmentIndex for the list) and one apply_operation at a time
// (scanning the table per operation), and checks that both give the same segmentation, report lines,
// error and undo records.
void check_same_replays(const std::vector<Operation>& ops, const Volume& v) {
  Replayed list, one;
  list.segmentation = one.segmentation = make_segmentation(v);
  ReplayContext c_list, c_one;
  c_list.history = &list.history;
  c_one.history = &one.history;
  c_list.report = [&](const std::string& l) { list.lines.push_back(l); };
  c_one.report = [&](const std::string& l) { one.lines.push_back(l); };
  try {
    apply_operations(ops, v, list.segmentation, c_list, "ops.json");
  } catch (const InputError& e) {
    list.error = e.field() + ": " + e.message();
  }
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string where = "operations[" + std::to_string(i) + "]";
    try {
      apply_operation(ops[i], v, one.segmentation, c_one, "ops.json", where);
    } catch (const InputError& e) {
      // apply_operations names the operation in errors that do not name it already.
      one.error = e.field().rfind(where, 0) == 0 ? e.field() + ": " + e.message()
                                                 : where + " (" + std::string(operation_name(ops[i])) + "): " + e.what();
      break;
    }
  }
  INFO(ops.size() << " operations: " << (list.error.empty() ? "no error" : list.error));
  CHECK(list.error == one.error);
  CHECK(list.lines == one.lines);
  REQUIRE(list.segmentation.segments == one.segmentation.segments);
  CHECK(list.segmentation.labels == one.segmentation.labels);
  // The same records: undoing both step by step passes through the same states, back to empty.
  REQUIRE(list.history.undo_count() == one.history.undo_count());
  while (list.history.can_undo()) {
    CHECK(list.history.next_undo()->description == one.history.next_undo()->description);
    list.history.undo(list.segmentation);
    one.history.undo(one.segmentation);
    REQUIRE(list.segmentation.segments == one.segmentation.segments);
    CHECK(list.segmentation.labels == one.segmentation.labels);
  }
  if (list.error.empty()) CHECK(list.segmentation.segments.empty());  // (a failed create leaves its segment)
}

}  // namespace

TEST_CASE("Replaying a list through one index gives what one operation at a time gives", "[session]") {
  const Volume v = replay_volume();
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    INFO("seed " << seed);
    Pcg32 rng = derive_stream(seed, 0x2e91a7);
    const std::vector<Operation> ops = random_operations(rng, 300);
    check_same_replays(ops, v);  // stops at its first refusal
    // The operations that succeed one at a time, as a long list (a refusal may still come: a failed create
    // left a segment behind in the filtering run).
    std::vector<Operation> good;
    Segmentation s = make_segmentation(v);
    ReplayContext c;
    for (const Operation& op : ops) {
      try {
        apply_operation(op, v, s, c, "", "");
        good.push_back(op);
      } catch (const InputError&) {
      }
    }
    check_same_replays(good, v);
  }
}

namespace {

// Runs `work` in a child process allowed `limit_s` seconds of CPU time (the kernel ends it with SIGXCPU
// past them) and returns the CPU seconds it took, or -1 if it failed or was ended. The bound is a count of
// work, not a wall-clock race: the old quadratic code needed minutes of CPU for what is asked here.
double child_cpu_seconds(const std::function<void()>& work, int limit_s) {
  rusage before{};
  getrusage(RUSAGE_CHILDREN, &before);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const rlimit limit{static_cast<rlim_t>(limit_s), static_cast<rlim_t>(limit_s + 5)};
    setrlimit(RLIMIT_CPU, &limit);
    int rc = 0;
    try {
      work();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: %s\n", e.what());
      rc = 3;
    }
    std::_Exit(rc);  // no Catch2 teardown, no atexit handlers in the child
  }
  REQUIRE(pid > 0);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  rusage after{};
  getrusage(RUSAGE_CHILDREN, &after);
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  const double cpu = seconds(after.ru_utime) + seconds(after.ru_stime) - seconds(before.ru_utime) - seconds(before.ru_stime);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return cpu;
}

void expect(bool condition, const std::string& what) {
  if (!condition) throw std::runtime_error(what);
}

}  // namespace

TEST_CASE("65535 creates and 200000 edits replay in linear time, and the 65536th create names its operation", "[session]") {
  // Was 4.5 min for the creates alone (each scanned and copied the whole table, 4000 took 0.37 s, 16000 5 s),
  // now ~0.1 s; 20 s of CPU allows sanitizers and a slow machine.
  const double cpu = child_cpu_seconds(
      [] {
        const Volume v = replay_volume();
        std::vector<Operation> ops;
        for (int i = 0; i < 65535; ++i) ops.emplace_back(CreateSegmentOp{"s" + std::to_string(i), std::nullopt, 3, i % 7 ? "s0" : ""});
        for (int i = 0; i < 200000; ++i) {
          const int k = (i / 5 * 7919) % 65535;  // five edits of one segment
          const std::string name = "s" + std::to_string(k);
          switch (i % 5) {
            case 0: ops.emplace_back(SetLabelOp{name, 1 + i / 5 % 5}); break;
            case 1: ops.emplace_back(RenameOp{name, name + "'"}); break;
            case 2: ops.emplace_back(RenameOp{name + "'", name}); break;
            case 3: ops.emplace_back(SetColourOp{name, Rgba{0.5f, 0.5f, 0.5f, 1}}); break;
            default: ops.emplace_back(SetParentOp{name, k == 0 || i / 5 % 2 ? "" : "s0"});
          }
          if (i % 1000 == 0) {
            GrowOp g;
            g.seed = {3, 3, 2};
            g.tolerance = 10;
            g.segment = name;
            ops.emplace_back(g);
          }
        }
        for (const bool with_history : {false, true}) {
          Segmentation s = make_segmentation(v);
          EditHistory history;
          ReplayContext c;
          if (with_history) c.history = &history;
          apply_operations(ops, v, s, c, "ops.json");
          expect(s.segments.size() == 65535, "not 65535 segments");
          expect(!with_history || history.undo_count() + history.dropped_count() == ops.size(), "a record missing");
          // One more is refused, naming the operation and the limit.
          try {
            apply_operations({CreateSegmentOp{"one more", std::nullopt, 3, ""}}, v, s, c, "ops.json");
            expect(false, "the 65536th segment was accepted");
          } catch (const InputError& e) {
            expect(e.field() == "operations[0] (create_segment)", "field " + e.field());
            expect(std::string(e.what()).find("at most 65535 segments") != std::string::npos, e.what());
          }
        }
      },
      20);
  CHECK(cpu >= 0);
  CHECK(cpu < 20);
}

TEST_CASE("65535 segments go through a .seg.nrrd and 400000 operations through a session file in linear time", "[session]") {
  // Were quadratic in the readers: the NRRD header's repeated-key scan (590k keys for 65535 segments: hours),
  // the header's end searched from the start after every 16 KiB (2.5 s for its 20 MB), and nlohmann's parse with
  // a callback (400k operations: 28 s). Now ~2 s and ~1 s; 30 s of CPU allows sanitizers and a slow machine.
  const auto dir = test::scratch_dir("bounded_files");
  const double cpu = child_cpu_seconds(
      [&] {
        const Volume v = replay_volume();
        Session session;
        session.volume = dir / "ct.nrrd";
        for (int i = 0; i < 65535; ++i) session.operations.emplace_back(CreateSegmentOp{"s" + std::to_string(i), std::nullopt, 3, ""});
        Segmentation s = make_segmentation(v);
        ReplayContext c;
        apply_operations(session.operations, v, s, c, "ops.json");
        write_seg_nrrd(s, dir / "all.seg.nrrd");
        const Segmentation back = read_seg_nrrd(dir / "all.seg.nrrd");
        expect(back.segments.size() == 65535 && back.segments.back().name == "s65534", "the segments read back differ");
        for (int i = 0; session.operations.size() < 400000; ++i)
          session.operations.emplace_back(SetLabelOp{"s" + std::to_string(i % 65535), 1 + i % 5});
        write_session(session, dir / "ops.json");
        expect(read_session(dir / "ops.json").operations == session.operations, "the operations read back differ");
      },
      30);
  CHECK(cpu >= 0);
  CHECK(cpu < 30);
}
