// zlib/gzip and bzip2 streams for the volume readers and writers.
#include "io/compression.h"

#include <bzlib.h>
#include <zlib.h>

#include <algorithm>
#include <climits>
#include <limits>
#include <memory>

#include "core/error.h"

namespace siv {
namespace {

constexpr std::size_t kChunk = std::size_t{1} << 30;  // zlib counts in uInt: feed at most 1 GiB at a time

[[noreturn]] void corrupt(const DataSource& source, const std::string& what) {
  throw InputError(source.file, source.field, what);
}

// Where decoded bytes go. The first `skip` bytes land in a scratch buffer and are dropped; the rest fill
// `out`, which grows up to `max_size` when `growable`. next() returns the span to decode into next, empty
// when the output is full.
class Sink {
 public:
  Sink(std::span<std::byte> fixed, std::vector<std::byte>* growable, std::uint64_t skip, std::uint64_t max_size)
      : fixed_(fixed), growable_(growable), skip_(skip), max_size_(max_size) {}

  std::span<std::byte> next() {
    if (produced_ < skip_)
      return std::span<std::byte>(scratch_, static_cast<std::size_t>(std::min<std::uint64_t>(sizeof scratch_, skip_ - produced_)));
    const std::uint64_t pos = produced_ - skip_;
    if (growable_) {
      if (pos == growable_->size() && growable_->size() < max_size_)
        growable_->resize(static_cast<std::size_t>(
            std::min<std::uint64_t>(max_size_, std::max<std::size_t>(growable_->size() * 2, std::size_t{1} << 16))));
      fixed_ = *growable_;
    }
    if (pos >= fixed_.size()) return {};
    return fixed_.subspan(static_cast<std::size_t>(pos), std::min(fixed_.size() - static_cast<std::size_t>(pos), kChunk));
  }
  void advance(std::size_t n) { produced_ += n; }
  std::uint64_t produced() const { return produced_ > skip_ ? produced_ - skip_ : 0; }
  std::uint64_t produced_with_skip() const { return produced_; }

 private:
  std::span<std::byte> fixed_;
  std::vector<std::byte>* growable_;
  std::uint64_t skip_, max_size_;
  std::uint64_t produced_ = 0;
  std::byte scratch_[1 << 16];
};

std::string too_much(const Sink& sink, bool growable, std::uint64_t limit) {
  return growable ? "compressed data inflate to more than the " + std::to_string(limit) + "-byte limit"
                  : "compressed data hold more bytes than the header declares (" + std::to_string(sink.produced()) + ")";
}

// Inflates every gzip member / zlib stream of `compressed` into `sink`. Each stream must end properly;
// bytes beyond the sink's capacity are an error.
void run_inflate(std::span<const std::byte> compressed, Sink& sink, bool growable, std::uint64_t limit,
                 const DataSource& source) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) corrupt(source, "cannot start the zlib decoder");
  struct Guard {
    z_stream* z;
    ~Guard() { inflateEnd(z); }
  } guard{&zs};

  const auto* in = reinterpret_cast<const Bytef*>(compressed.data());
  std::size_t in_left = compressed.size();
  Bytef overflow_probe = 0;
  for (;;) {
    if (zs.avail_in == 0 && in_left > 0) {
      const std::size_t n = std::min(in_left, kChunk);
      zs.next_in = const_cast<Bytef*>(in);
      zs.avail_in = static_cast<uInt>(n);
      in += n;
      in_left -= n;
    }
    const std::span<std::byte> room = sink.next();
    const std::size_t room_size = room.empty() ? 1 : room.size();
    zs.next_out = room.empty() ? &overflow_probe : reinterpret_cast<Bytef*>(room.data());
    zs.avail_out = static_cast<uInt>(room_size);
    const int rc = inflate(&zs, Z_NO_FLUSH);
    const std::size_t got = room_size - zs.avail_out;
    if (room.empty() && got > 0) corrupt(source, too_much(sink, growable, limit));
    if (!room.empty()) sink.advance(got);
    const bool input_done = zs.avail_in == 0 && in_left == 0;
    if (rc == Z_STREAM_END) {
      if (input_done) return;
      inflateReset(&zs);  // another gzip member follows
      continue;
    }
    if (rc == Z_OK || (rc == Z_BUF_ERROR && !input_done)) continue;
    if (rc == Z_BUF_ERROR) corrupt(source, "compressed data end before the stream is complete (truncated file?)");
    corrupt(source, std::string("corrupt compressed data: ") + (zs.msg ? zs.msg : "zlib error " + std::to_string(rc)));
  }
}

// Decompresses every bzip2 stream of `compressed` into `sink` (pbzip2 writes several streams).
void run_bunzip2(std::span<const std::byte> compressed, Sink& sink, const DataSource& source) {
  bz_stream bz{};
  if (BZ2_bzDecompressInit(&bz, 0, 0) != BZ_OK) corrupt(source, "cannot start the bzip2 decoder");
  struct Guard {
    bz_stream* b;
    ~Guard() { BZ2_bzDecompressEnd(b); }
  } guard{&bz};

  const char* in = reinterpret_cast<const char*>(compressed.data());
  std::size_t in_left = compressed.size();
  char overflow_probe = 0;
  for (;;) {
    if (bz.avail_in == 0 && in_left > 0) {
      const std::size_t n = std::min(in_left, kChunk);
      bz.next_in = const_cast<char*>(in);
      bz.avail_in = static_cast<unsigned>(n);
      in += n;
      in_left -= n;
    }
    const std::span<std::byte> room = sink.next();
    const std::size_t room_size = room.empty() ? 1 : room.size();
    bz.next_out = room.empty() ? &overflow_probe : reinterpret_cast<char*>(room.data());
    bz.avail_out = static_cast<unsigned>(room_size);
    const int rc = BZ2_bzDecompress(&bz);
    const std::size_t got = room_size - bz.avail_out;
    if (room.empty() && got > 0) corrupt(source, too_much(sink, false, 0));
    if (!room.empty()) sink.advance(got);
    const bool input_done = bz.avail_in == 0 && in_left == 0;
    if (rc == BZ_STREAM_END) {
      if (input_done) return;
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
    if (input_done && got == 0) corrupt(source, "bzip2 data end before the stream is complete (truncated file?)");
  }
}

void require_filled(const Sink& sink, std::uint64_t skip, std::uint64_t expected, const DataSource& source) {
  if (sink.produced_with_skip() != skip + expected)
    corrupt(source, "compressed data hold " + std::to_string(sink.produced_with_skip()) + " bytes, the header declares " +
                        std::to_string(skip + expected));
}

}  // namespace

void decompress_into(std::span<const std::byte> compressed, Compression compression, std::uint64_t skip,
                     std::span<std::byte> out, const DataSource& source) {
  auto sink = std::make_unique<Sink>(out, nullptr, skip, out.size());
  if (compression == Compression::Bzip2)
    run_bunzip2(compressed, *sink, source);
  else
    run_inflate(compressed, *sink, false, out.size(), source);
  require_filled(*sink, skip, out.size(), source);
}

std::vector<std::byte> inflate_exact(std::span<const std::byte> compressed, std::uint64_t expected_size,
                                     const DataSource& source) {
  std::vector<std::byte> out(static_cast<std::size_t>(expected_size));
  decompress_into(compressed, Compression::Zlib, 0, out, source);
  return out;
}

std::vector<std::byte> inflate_all(std::span<const std::byte> compressed, std::uint64_t max_size,
                                   const DataSource& source) {
  std::vector<std::byte> out;
  auto sink = std::make_unique<Sink>(std::span<std::byte>(), &out, 0, max_size);
  run_inflate(compressed, *sink, true, max_size, source);
  out.resize(static_cast<std::size_t>(sink->produced()));
  return out;
}

std::vector<std::byte> bunzip2_exact(std::span<const std::byte> compressed, std::uint64_t expected_size,
                                     const DataSource& source) {
  std::vector<std::byte> out(static_cast<std::size_t>(expected_size));
  decompress_into(compressed, Compression::Bzip2, 0, out, source);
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
  char empty = 0;  // libbzip2 rejects a null source even for zero bytes
  const int rc = BZ2_bzBuffToBuffCompress(reinterpret_cast<char*>(out.data()), &size,
                                          raw.empty() ? &empty : const_cast<char*>(reinterpret_cast<const char*>(raw.data())),
                                          static_cast<unsigned>(raw.size()), 9, 0, 0);
  if (rc != BZ_OK) throw Error("bzip2 encoder failed (error " + std::to_string(rc) + ")");
  out.resize(size);
  return out;
}

}  // namespace siv
