// zlib/gzip and bzip2 streams for the volume readers and writers.
#include "io/compression.h"

#include <bzlib.h>
#include <zlib.h>

#include <algorithm>
#include <climits>
#include <limits>

#include "core/error.h"

namespace siv {
namespace {

constexpr std::size_t kChunk = std::size_t{1} << 30;  // zlib counts in uInt: feed at most 1 GiB at a time

[[noreturn]] void corrupt(const DataSource& source, const std::string& what) {
  throw InputError(source.file, source.field, what);
}

// Inflates `compressed` into `out`, growing it up to `max_size` when `growable`. Every stream must end
// properly; bytes beyond the capacity of `out` are an error. Returns the number of bytes produced.
std::uint64_t run_inflate(std::span<const std::byte> compressed, std::vector<std::byte>& out, bool growable,
                          std::uint64_t max_size, const DataSource& source) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) corrupt(source, "cannot start the zlib decoder");
  struct Guard {
    z_stream* z;
    ~Guard() { inflateEnd(z); }
  } guard{&zs};

  const auto* in = reinterpret_cast<const Bytef*>(compressed.data());
  std::size_t in_left = compressed.size();
  std::uint64_t produced = 0;
  Bytef overflow_probe = 0;
  for (;;) {
    if (zs.avail_in == 0 && in_left > 0) {
      const std::size_t n = std::min(in_left, kChunk);
      zs.next_in = const_cast<Bytef*>(in);
      zs.avail_in = static_cast<uInt>(n);
      in += n;
      in_left -= n;
    }
    if (produced == out.size() && growable && out.size() < max_size)
      out.resize(static_cast<std::size_t>(
          std::min<std::uint64_t>(max_size, std::max<std::size_t>(out.size() * 2, std::size_t{1} << 16))));
    const bool has_room = produced < out.size();
    const std::size_t room = has_room ? std::min(static_cast<std::size_t>(out.size() - produced), kChunk) : 1;
    zs.next_out = has_room ? reinterpret_cast<Bytef*>(out.data() + produced) : &overflow_probe;
    zs.avail_out = static_cast<uInt>(room);
    const int rc = inflate(&zs, Z_NO_FLUSH);
    const std::size_t got = room - zs.avail_out;
    if (!has_room && got > 0)
      corrupt(source, growable ? "compressed data inflate to more than the " + std::to_string(max_size) + "-byte limit"
                               : "compressed data hold more bytes than the header declares (" +
                                     std::to_string(out.size()) + ")");
    produced += has_room ? got : 0;
    const bool input_done = zs.avail_in == 0 && in_left == 0;
    if (rc == Z_STREAM_END) {
      if (input_done) break;
      inflateReset(&zs);  // another gzip member follows
      continue;
    }
    if (rc == Z_OK) continue;
    if (rc == Z_BUF_ERROR && !input_done) continue;
    if (rc == Z_BUF_ERROR) corrupt(source, "compressed data end before the stream is complete (truncated file?)");
    corrupt(source, std::string("corrupt compressed data: ") + (zs.msg ? zs.msg : "zlib error " + std::to_string(rc)));
  }
  return produced;
}

}  // namespace

std::vector<std::byte> inflate_exact(std::span<const std::byte> compressed, std::uint64_t expected_size,
                                     const DataSource& source) {
  std::vector<std::byte> out(static_cast<std::size_t>(expected_size));
  const std::uint64_t produced = run_inflate(compressed, out, false, expected_size, source);
  if (produced != expected_size)
    corrupt(source, "compressed data hold " + std::to_string(produced) + " bytes, the header declares " +
                        std::to_string(expected_size));
  return out;
}

std::vector<std::byte> inflate_all(std::span<const std::byte> compressed, std::uint64_t max_size,
                                   const DataSource& source) {
  std::vector<std::byte> out;
  const std::uint64_t produced = run_inflate(compressed, out, true, max_size, source);
  out.resize(static_cast<std::size_t>(produced));
  return out;
}

std::vector<std::byte> bunzip2_exact(std::span<const std::byte> compressed, std::uint64_t expected_size,
                                     const DataSource& source) {
  std::vector<std::byte> out(static_cast<std::size_t>(expected_size));
  bz_stream bz{};
  if (BZ2_bzDecompressInit(&bz, 0, 0) != BZ_OK) corrupt(source, "cannot start the bzip2 decoder");
  struct Guard {
    bz_stream* b;
    ~Guard() { BZ2_bzDecompressEnd(b); }
  } guard{&bz};

  const char* in = reinterpret_cast<const char*>(compressed.data());
  std::size_t in_left = compressed.size();
  std::uint64_t produced = 0;
  char probe = 0;
  for (;;) {
    if (bz.avail_in == 0 && in_left > 0) {
      const std::size_t n = std::min(in_left, kChunk);
      bz.next_in = const_cast<char*>(in);
      bz.avail_in = static_cast<unsigned>(n);
      in += n;
      in_left -= n;
    }
    const bool full = produced == expected_size;
    const std::size_t room = full ? 1 : std::min<std::size_t>(static_cast<std::size_t>(expected_size - produced), kChunk);
    bz.next_out = full ? &probe : reinterpret_cast<char*>(out.data() + produced);
    bz.avail_out = static_cast<unsigned>(room);
    const int rc = BZ2_bzDecompress(&bz);
    const std::size_t got = room - bz.avail_out;
    if (full && got > 0)
      corrupt(source, "compressed data hold more bytes than the header declares (" + std::to_string(expected_size) + ")");
    produced += full ? 0 : got;
    if (rc == BZ_STREAM_END) {
      if (bz.avail_in == 0 && in_left == 0) break;
      // Another bzip2 stream follows (pbzip2 writes several): restart the decoder.
      const char* rest = bz.next_in;
      const unsigned rest_n = bz.avail_in;
      BZ2_bzDecompressEnd(&bz);
      bz = bz_stream{};
      if (BZ2_bzDecompressInit(&bz, 0, 0) != BZ_OK) corrupt(source, "cannot restart the bzip2 decoder");
      bz.next_in = const_cast<char*>(rest);
      bz.avail_in = rest_n;
      continue;
    }
    if (rc != BZ_OK) corrupt(source, "corrupt bzip2 data (error " + std::to_string(rc) + ")");
    if (bz.avail_in == 0 && in_left == 0 && got == 0)
      corrupt(source, "bzip2 data end before the stream is complete (truncated file?)");
  }
  if (produced != expected_size)
    corrupt(source, "compressed data hold " + std::to_string(produced) + " bytes, the header declares " +
                        std::to_string(expected_size));
  return out;
}

std::vector<std::byte> deflate_bytes(std::span<const std::byte> raw, DeflateFormat format, int level) {
  z_stream zs{};
  const int window = format == DeflateFormat::Gzip ? 15 + 16 : 15;
  if (deflateInit2(&zs, level, Z_DEFLATED, window, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw Error("cannot start the zlib encoder");
  std::vector<std::byte> out(deflateBound(&zs, static_cast<uLong>(std::min<std::size_t>(raw.size(), kChunk))) + 64);
  const auto* in = reinterpret_cast<const Bytef*>(raw.data());
  std::size_t in_left = raw.size();
  std::size_t produced = 0;
  int rc = Z_OK;
  do {
    if (zs.avail_in == 0 && in_left > 0) {
      const std::size_t n = std::min(in_left, kChunk);
      zs.next_in = const_cast<Bytef*>(in);
      zs.avail_in = static_cast<uInt>(n);
      in += n;
      in_left -= n;
    }
    if (produced == out.size()) out.resize(out.size() * 2);
    const std::size_t room = std::min(out.size() - produced, kChunk);
    zs.next_out = reinterpret_cast<Bytef*>(out.data() + produced);
    zs.avail_out = static_cast<uInt>(room);
    rc = deflate(&zs, in_left == 0 ? Z_FINISH : Z_NO_FLUSH);
    produced += room - zs.avail_out;
  } while (rc != Z_STREAM_END && (rc == Z_OK || rc == Z_BUF_ERROR));
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw Error("zlib encoder failed");
  out.resize(produced);
  return out;
}

std::vector<std::byte> bzip2_bytes(std::span<const std::byte> raw) {
  if (raw.size() > std::numeric_limits<unsigned>::max() / 2) throw Error("bzip2: data too large to compress in one piece");
  unsigned size = static_cast<unsigned>(raw.size() + raw.size() / 100 + 600);
  std::vector<std::byte> out(size);
  const int rc = BZ2_bzBuffToBuffCompress(reinterpret_cast<char*>(out.data()), &size,
                                          const_cast<char*>(reinterpret_cast<const char*>(raw.data())),
                                          static_cast<unsigned>(raw.size()), 9, 0, 0);
  if (rc != BZ_OK) throw Error("bzip2 encoder failed (error " + std::to_string(rc) + ")");
  out.resize(size);
  return out;
}

}  // namespace siv
