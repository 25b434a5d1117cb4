// gzip/zlib and bzip2: round trips, and every way a stream can be wrong ends in an InputError that names
// the file and the field.
#include "io/compression.h"

#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"

namespace {

using Bytes = std::vector<std::byte>;

const siv::DataSource kSource{"volumes/head.nrrd", "encoding"};

// Half random, half repetitive: compresses a little and exercises both literal and match coding.
Bytes sample_bytes(std::size_t n, std::uint64_t seed = 1) {
  siv::Pcg32 rng(seed, 9);
  Bytes out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = static_cast<std::byte>(i % 2 == 0 ? rng.next_u32() & 0xffu : (i / 64) & 0xffu);
  return out;
}

Bytes join(const Bytes& a, const Bytes& b) {
  Bytes out = a;
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

// Runs f and checks that it throws an InputError naming kSource; returns the message.
template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const siv::InputError& e) {
    CHECK(e.file() == kSource.file);
    CHECK(e.field() == kSource.field);
    const std::string what = e.what();
    CHECK(what.find("volumes/head.nrrd") != std::string::npos);
    CHECK(what.find("encoding") != std::string::npos);
    return what;
  } catch (const std::exception& e) {
    FAIL("threw something other than InputError: " << e.what());
    return {};
  }
  FAIL("did not throw");
  return {};
}

}  // namespace

TEST_CASE("gzip and zlib round trip", "[compression]") {
  const auto format = GENERATE(siv::DeflateFormat::Gzip, siv::DeflateFormat::Zlib);
  const auto size = GENERATE(std::size_t{0}, std::size_t{1}, std::size_t{1000}, std::size_t{300000});
  const auto level = GENERATE(1, 6, 9);
  const Bytes raw = sample_bytes(size);
  const Bytes packed = siv::deflate_bytes(raw, format, level);
  REQUIRE(packed.size() >= 2);
  if (format == siv::DeflateFormat::Gzip) {
    CHECK(packed[0] == std::byte{0x1f});
    CHECK(packed[1] == std::byte{0x8b});
  } else {
    CHECK(packed[0] == std::byte{0x78});
  }
  CHECK(siv::inflate_exact(packed, raw.size(), kSource) == raw);
  CHECK(siv::inflate_all(packed, raw.size() + 10, kSource) == raw);
  CHECK(siv::inflate_all(packed, raw.size(), kSource) == raw);  // exactly at the limit is fine
}

TEST_CASE("deflate output is deterministic and carries no time stamp", "[compression]") {
  const Bytes raw = sample_bytes(50000, 3);
  const Bytes a = siv::deflate_bytes(raw, siv::DeflateFormat::Gzip);
  const Bytes b = siv::deflate_bytes(raw, siv::DeflateFormat::Gzip);
  CHECK(a == b);
  REQUIRE(a.size() > 10);
  for (int i = 4; i < 8; ++i) CHECK(a[static_cast<std::size_t>(i)] == std::byte{0});  // MTIME
  CHECK((static_cast<unsigned>(a[3]) & 0x08u) == 0);                                  // no FNAME
  CHECK(siv::deflate_bytes(raw, siv::DeflateFormat::Zlib, 9) == siv::deflate_bytes(raw, siv::DeflateFormat::Zlib, 9));
  CHECK(siv::bzip2_bytes(raw) == siv::bzip2_bytes(raw));
}

TEST_CASE("concatenated gzip members are joined", "[compression]") {
  const Bytes a = sample_bytes(7000, 4), b = sample_bytes(3000, 5), c = sample_bytes(1, 6);
  const Bytes packed = join(join(siv::deflate_bytes(a, siv::DeflateFormat::Gzip),
                                 siv::deflate_bytes(b, siv::DeflateFormat::Gzip, 1)),
                            siv::deflate_bytes(c, siv::DeflateFormat::Gzip));
  const Bytes whole = join(join(a, b), c);
  CHECK(siv::inflate_exact(packed, whole.size(), kSource) == whole);
  CHECK(siv::inflate_all(packed, 1 << 20, kSource) == whole);
}

TEST_CASE("inflate_exact rejects truncated, corrupt and wrongly sized streams", "[compression]") {
  const auto format = GENERATE(siv::DeflateFormat::Gzip, siv::DeflateFormat::Zlib);
  const Bytes raw = sample_bytes(40000, 7);
  const Bytes packed = siv::deflate_bytes(raw, format);
  REQUIRE(packed.size() > 100);

  SECTION("truncated in the middle") {
    const Bytes cut(packed.begin(), packed.begin() + static_cast<std::ptrdiff_t>(packed.size() / 2));
    const std::string what = input_error_of([&] { siv::inflate_exact(cut, raw.size(), kSource); });
    CHECK(what.find("truncated") != std::string::npos);
  }
  SECTION("truncated by the last bytes (the check sum)") {
    const Bytes cut(packed.begin(), packed.end() - 3);
    input_error_of([&] { siv::inflate_exact(cut, raw.size(), kSource); });
  }
  SECTION("empty input") {
    input_error_of([&] { siv::inflate_exact({}, raw.size(), kSource); });
  }
  SECTION("bytes flipped mid-stream") {
    Bytes bad = packed;
    for (std::size_t i = bad.size() / 2; i < bad.size() / 2 + 8; ++i) bad[i] ^= std::byte{0xa5};
    input_error_of([&] { siv::inflate_exact(bad, raw.size(), kSource); });
  }
  SECTION("one bit flipped in the check sum") {
    Bytes bad = packed;
    bad[bad.size() - 5] ^= std::byte{0x01};
    input_error_of([&] { siv::inflate_exact(bad, raw.size(), kSource); });
  }
  SECTION("not compressed at all") {
    input_error_of([&] { siv::inflate_exact(raw, raw.size(), kSource); });
  }
  SECTION("the stream holds more bytes than expected") {
    const std::string what = input_error_of([&] { siv::inflate_exact(packed, raw.size() - 1, kSource); });
    CHECK(what.find("more bytes") != std::string::npos);
    input_error_of([&] { siv::inflate_exact(packed, 0, kSource); });
  }
  SECTION("the stream holds fewer bytes than expected") {
    const std::string what = input_error_of([&] { siv::inflate_exact(packed, raw.size() + 1, kSource); });
    CHECK(what.find(std::to_string(raw.size())) != std::string::npos);
  }
  SECTION("garbage after the stream") {
    Bytes bad = packed;
    bad.push_back(std::byte{0x42});
    bad.push_back(std::byte{0x17});
    input_error_of([&] { siv::inflate_exact(bad, raw.size(), kSource); });
  }
}

TEST_CASE("inflate_all refuses to grow past its limit", "[compression]") {
  const Bytes raw(200000, std::byte{0x55});  // compresses to almost nothing: a zip-bomb in miniature
  const Bytes packed = siv::deflate_bytes(raw, siv::DeflateFormat::Gzip);
  const std::string what = input_error_of([&] { siv::inflate_all(packed, 100000, kSource); });
  CHECK(what.find("100000") != std::string::npos);
  input_error_of([&] { siv::inflate_all(packed, raw.size() - 1, kSource); });
  input_error_of([&] { siv::inflate_all(packed, 0, kSource); });
  CHECK(siv::inflate_all(packed, raw.size(), kSource) == raw);
  // A truncated stream of unknown size is still an error, not a short result.
  const Bytes cut(packed.begin(), packed.end() - 8);
  input_error_of([&] { siv::inflate_all(cut, 1 << 20, kSource); });
}

TEST_CASE("bzip2 round trip", "[compression]") {
  const auto size = GENERATE(std::size_t{1}, std::size_t{5000}, std::size_t{1200000});
  const Bytes raw = sample_bytes(size, 11);
  const Bytes packed = siv::bzip2_bytes(raw);
  REQUIRE(packed.size() >= 3);
  CHECK(packed[0] == std::byte{'B'});
  CHECK(packed[1] == std::byte{'Z'});
  CHECK(packed[2] == std::byte{'h'});
  CHECK(siv::bunzip2_exact(packed, raw.size(), kSource) == raw);
}

TEST_CASE("bzip2 of empty data round trips", "[compression]") {
  // What `bzip2 < /dev/null` writes: the header and the end-of-stream marker with a zero CRC.
  const Bytes empty_file = {std::byte{0x42}, std::byte{0x5a}, std::byte{0x68}, std::byte{0x39}, std::byte{0x17},
                            std::byte{0x72}, std::byte{0x45}, std::byte{0x38}, std::byte{0x50}, std::byte{0x90},
                            std::byte{0x00}, std::byte{0x00}, std::byte{0x00}, std::byte{0x00}};
  CHECK(siv::bunzip2_exact(empty_file, 0, kSource).empty());
  input_error_of([&] { siv::bunzip2_exact(empty_file, 1, kSource); });
  // bzip2_bytes must compress an empty span too (an empty vector's data() is null).
  Bytes packed;
  REQUIRE_NOTHROW(packed = siv::bzip2_bytes({}));
  CHECK(siv::bunzip2_exact(packed, 0, kSource).empty());
}

TEST_CASE("concatenated bzip2 streams are joined", "[compression]") {
  const Bytes a = sample_bytes(9000, 12), b = sample_bytes(4000, 13);
  const Bytes packed = join(siv::bzip2_bytes(a), siv::bzip2_bytes(b));
  CHECK(siv::bunzip2_exact(packed, a.size() + b.size(), kSource) == join(a, b));
}

TEST_CASE("bunzip2_exact rejects truncated, corrupt and wrongly sized streams", "[compression]") {
  const Bytes raw = sample_bytes(40000, 14);
  const Bytes packed = siv::bzip2_bytes(raw);
  REQUIRE(packed.size() > 100);

  SECTION("truncated in the middle") {
    const Bytes cut(packed.begin(), packed.begin() + static_cast<std::ptrdiff_t>(packed.size() / 2));
    const std::string what = input_error_of([&] { siv::bunzip2_exact(cut, raw.size(), kSource); });
    CHECK(what.find("truncated") != std::string::npos);
  }
  SECTION("truncated by the last bytes") {
    const Bytes cut(packed.begin(), packed.end() - 2);
    input_error_of([&] { siv::bunzip2_exact(cut, raw.size(), kSource); });
  }
  SECTION("empty input") {
    input_error_of([&] { siv::bunzip2_exact({}, raw.size(), kSource); });
  }
  SECTION("bytes flipped mid-stream") {
    Bytes bad = packed;
    for (std::size_t i = bad.size() / 2; i < bad.size() / 2 + 8; ++i) bad[i] ^= std::byte{0xa5};
    input_error_of([&] { siv::bunzip2_exact(bad, raw.size(), kSource); });
  }
  SECTION("not compressed at all") {
    input_error_of([&] { siv::bunzip2_exact(raw, raw.size(), kSource); });
  }
  SECTION("the stream holds more bytes than expected") {
    const std::string what = input_error_of([&] { siv::bunzip2_exact(packed, raw.size() - 1, kSource); });
    CHECK(what.find("more bytes") != std::string::npos);
  }
  SECTION("the stream holds fewer bytes than expected") {
    input_error_of([&] { siv::bunzip2_exact(packed, raw.size() + 1, kSource); });
  }
  SECTION("garbage after the stream") {
    Bytes bad = packed;
    bad.push_back(std::byte{0x42});
    input_error_of([&] { siv::bunzip2_exact(bad, raw.size(), kSource); });
  }
}
