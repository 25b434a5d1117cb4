// Tests of src/io/slice_sequence: PNG and TIFF slice stacks written here (by the SIV writer, by libpng's
// simplified API and by libtiff) read back bit for bit; file naming and selection; every bad input names
// the file and the field.
#include "io/slice_sequence.h"

#include <png.h>
#include <tiffio.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>

#include "core/error.h"
#include "io/file_io.h"
#include "support/test_paths.h"

namespace {

namespace fs = std::filesystem;
using Catch::Contains;

// A volume whose every sample differs from its neighbours along x, y and z (so a transposed, flipped or
// reordered read cannot match), with values spread over the type's range.
template <class T>
siv::Volume make_ramp(siv::Size3 size) {
  siv::Array3<T> a(size);
  for (std::int64_t z = 0; z < size.z; ++z)
    for (std::int64_t y = 0; y < size.y; ++y)
      for (std::int64_t x = 0; x < size.x; ++x) {
        const std::uint64_t v = static_cast<std::uint64_t>(x * 7 + y * 131 + z * 1031) * 2654435761u;
        if constexpr (std::is_floating_point_v<T>)
          a(x, y, z) = static_cast<T>(static_cast<double>(v % 100000) / 7.0 - 5000.0);
        else
          a(x, y, z) = static_cast<T>(v >> 13);
      }
  siv::Volume vol;
  vol.voxels = std::move(a);
  return vol;
}

// Slice z of a volume as its own one-slice volume.
siv::Volume slice_of(const siv::Volume& v, std::int64_t z) {
  return siv::visit_voxels(v, [&](const auto& a) {
    using T = std::remove_cvref_t<decltype(a.data()[0])>;
    siv::Array3<T> out({a.size().x, a.size().y, 1});
    for (std::int64_t y = 0; y < a.size().y; ++y)
      for (std::int64_t x = 0; x < a.size().x; ++x) out(x, y, 0) = a(x, y, z);
    siv::Volume s;
    s.voxels = std::move(out);
    return s;
  });
}

// Slices z0, z1, ... of `v` stacked as one volume.
siv::Volume stack_of(const siv::Volume& v, const std::vector<std::int64_t>& zs) {
  return siv::visit_voxels(v, [&](const auto& a) {
    using T = std::remove_cvref_t<decltype(a.data()[0])>;
    siv::Array3<T> out({a.size().x, a.size().y, static_cast<std::int64_t>(zs.size())});
    for (std::size_t k = 0; k < zs.size(); ++k)
      for (std::int64_t y = 0; y < a.size().y; ++y)
        for (std::int64_t x = 0; x < a.size().x; ++x)
          out(x, y, static_cast<std::int64_t>(k)) = a(x, y, zs[k]);
    siv::Volume s;
    s.voxels = std::move(out);
    return s;
  });
}

// Writes 8-bit PNGs through libpng's simplified API (row 0 of `pixels` first): grey, grey+alpha or RGB.
void write_png_simple(const fs::path& file, int width, int height, png_uint_32 format,
                      const std::vector<std::uint8_t>& pixels) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = format;
  REQUIRE(png_image_write_to_file(&image, file.c_str(), 0, pixels.data(), 0, nullptr) != 0);
}

// Writes a greyscale PNG through libpng's low-level API, for what the simplified API cannot write: Adam7
// interlacing, bit depths below 8, 16 bits with no gamma handling. `packed` holds the rows exactly as the
// file stores them (top row first; 16-bit samples big-endian, sub-byte samples packed from the high bit).
bool encode_png_rows(png_structp png, png_infop info, png_bytepp rows, png_uint_32 width, png_uint_32 height,
                     int bit_depth, int interlace) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, width, height, bit_depth, PNG_COLOR_TYPE_GRAY, interlace,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

void write_png_lowlevel(const fs::path& file, png_uint_32 width, png_uint_32 height, int bit_depth,
                        int interlace, std::vector<std::uint8_t> packed) {
  const std::size_t row_bytes =
      (static_cast<std::size_t>(width) * static_cast<std::size_t>(bit_depth) + 7) / 8;
  REQUIRE(packed.size() == row_bytes * height);
  std::vector<png_bytep> rows;
  for (png_uint_32 y = 0; y < height; ++y) rows.push_back(packed.data() + y * row_bytes);
  std::FILE* f = std::fopen(file.c_str(), "wb");
  REQUIRE(f);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  const bool ok = encode_png_rows(png, info, rows.data(), width, height, bit_depth, interlace);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
  REQUIRE(ok);
}

struct TiffLayout {
  bool tiled = false;
  std::uint32_t tile_width = 16, tile_height = 16;
  std::uint32_t rows_per_strip = 3;
  std::uint16_t compression = COMPRESSION_NONE;
  std::uint16_t samples = 1;
  const char* mode = "w";  // "wb": big-endian file
  int directories = 1;     // > 1: the same image again in further directories, inverted
};

struct TiffCloser {
  void operator()(TIFF* t) const { TIFFClose(t); }
};

// Writes slice z of `v` as a one-sample TIFF of v's type (samples = 3: the grey value in every sample).
void write_tiff(const fs::path& file, const siv::Volume& v, std::int64_t z, const TiffLayout& layout) {
  const siv::Size3 s = v.size();
  const siv::ScalarType type = v.type();
  const auto sample = static_cast<std::uint16_t>(siv::scalar_size(type));
  const std::uint16_t format = siv::is_floating(type) ? SAMPLEFORMAT_IEEEFP
                               : siv::is_signed(type) ? SAMPLEFORMAT_INT
                                                      : SAMPLEFORMAT_UINT;
  std::unique_ptr<TIFF, TiffCloser> tif(TIFFOpen(file.c_str(), layout.mode));
  REQUIRE(tif);
  const auto all = siv::voxel_bytes(v);
  const std::size_t slice_bytes = static_cast<std::size_t>(s.x * s.y) * sample;
  for (int dir = 0; dir < layout.directories; ++dir) {
    std::vector<std::byte> pixels(
        all.begin() + static_cast<std::ptrdiff_t>(z * static_cast<std::int64_t>(slice_bytes)),
        all.begin() + static_cast<std::ptrdiff_t>((z + 1) * static_cast<std::int64_t>(slice_bytes)));
    if (dir > 0)
      for (auto& b : pixels) b = ~b;
    if (layout.samples > 1) {
      std::vector<std::byte> wide(pixels.size() * layout.samples);
      for (std::size_t i = 0; i < pixels.size() / sample; ++i)
        for (std::uint16_t c = 0; c < layout.samples; ++c)
          std::memcpy(&wide[(i * layout.samples + c) * sample], &pixels[i * sample], sample);
      pixels = std::move(wide);
    }
    TIFFSetField(tif.get(), TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(s.x));
    TIFFSetField(tif.get(), TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(s.y));
    TIFFSetField(tif.get(), TIFFTAG_SAMPLESPERPIXEL, layout.samples);
    TIFFSetField(tif.get(), TIFFTAG_BITSPERSAMPLE, static_cast<std::uint16_t>(sample * 8));
    TIFFSetField(tif.get(), TIFFTAG_SAMPLEFORMAT, format);
    TIFFSetField(tif.get(), TIFFTAG_PHOTOMETRIC,
                 layout.samples == 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tif.get(), TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif.get(), TIFFTAG_COMPRESSION, layout.compression);
    const std::size_t pixel_bytes = static_cast<std::size_t>(sample) * layout.samples;
    if (layout.tiled) {
      TIFFSetField(tif.get(), TIFFTAG_TILEWIDTH, layout.tile_width);
      TIFFSetField(tif.get(), TIFFTAG_TILELENGTH, layout.tile_height);
      std::vector<std::byte> tile(static_cast<std::size_t>(layout.tile_width) * layout.tile_height *
                                  pixel_bytes);
      for (std::uint32_t ty = 0; ty < s.y; ty += layout.tile_height)
        for (std::uint32_t tx = 0; tx < s.x; tx += layout.tile_width) {
          std::fill(tile.begin(), tile.end(), std::byte{0x5a});  // padding outside the image
          for (std::uint32_t r = 0; r < layout.tile_height && ty + r < s.y; ++r)
            for (std::uint32_t c = 0; c < layout.tile_width && tx + c < s.x; ++c)
              std::memcpy(&tile[(r * layout.tile_width + c) * pixel_bytes],
                          &pixels[((ty + r) * static_cast<std::size_t>(s.x) + tx + c) * pixel_bytes],
                          pixel_bytes);
          REQUIRE(TIFFWriteTile(tif.get(), tile.data(), tx, ty, 0, 0) >= 0);
        }
    } else {
      TIFFSetField(tif.get(), TIFFTAG_ROWSPERSTRIP, layout.rows_per_strip);
      for (std::uint32_t y = 0; y < s.y; ++y)
        REQUIRE(TIFFWriteScanline(tif.get(), &pixels[y * static_cast<std::size_t>(s.x) * pixel_bytes], y,
                                  0) >= 0);
    }
    REQUIRE(TIFFWriteDirectory(tif.get()) == 1);
  }
}

void write_bytes(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

siv::SliceSequenceParams params_with(siv::SliceSelection selection) {
  siv::SliceSequenceParams p;
  p.selection = selection;
  return p;
}

std::vector<std::string> names(const std::vector<fs::path>& files) {
  std::vector<std::string> out;
  for (const auto& f : files) out.push_back(f.filename().string());
  return out;
}

}  // namespace

TEST_CASE("8-bit PNG slices written and read back are bit-identical", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_png8");
  const siv::Volume v = make_ramp<std::uint8_t>({37, 21, 5});
  siv::write_slice_sequence(v, dir / "ct_%03d.png");
  CHECK(siv::test::list_dir(dir) ==
        std::vector<std::string>{"ct_000.png", "ct_001.png", "ct_002.png", "ct_003.png", "ct_004.png"});

  siv::SliceSequenceParams params;
  params.spacing_mm = {0.5, 0.25, 1.5};
  const siv::Volume by_pattern = siv::read_slice_sequence(dir / "ct_%03d.png", params);
  const siv::Volume by_folder = siv::read_slice_sequence(dir, params);
  CHECK(by_pattern.type() == siv::ScalarType::U8);
  CHECK(siv::same_voxels(by_pattern, v));
  CHECK(siv::same_voxels(by_folder, v));
  CHECK(by_pattern.spacing_mm == Eigen::Vector3d(0.5, 0.25, 1.5));
  CHECK(by_pattern.origin_mm == Eigen::Vector3d::Zero());
  CHECK(by_pattern.direction == Eigen::Matrix3d::Identity());
  CHECK(by_pattern.unit.empty());
  CHECK(by_pattern.source_path == dir / "ct_%03d.png");
  CHECK(by_folder.source_path == dir);
}

TEST_CASE("16-bit PNG slices keep every bit (big-endian in the file)", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_png16");
  const siv::Volume v = make_ramp<std::uint16_t>({19, 33, 4});
  REQUIRE(siv::value_range(v).max > 255);
  siv::write_slice_sequence(v, dir / "s%d.png");
  CHECK(siv::test::list_dir(dir) == std::vector<std::string>{"s0.png", "s1.png", "s2.png", "s3.png"});
  const siv::Volume back = siv::read_slice_sequence(dir, {});
  CHECK(back.type() == siv::ScalarType::U16);
  CHECK(siv::same_voxels(back, v));

  // libpng's simplified reader (another code path, which undoes the file's big-endian order itself) sees
  // the samples we wrote.
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_file(&image, (dir / "s2.png").c_str()) != 0);
  CHECK(image.width == 19);
  CHECK(image.height == 33);
  CHECK((image.format & PNG_FORMAT_FLAG_LINEAR) != 0);  // 16-bit
  image.format = PNG_FORMAT_LINEAR_Y;
  std::vector<std::uint16_t> samples(19 * 33);
  REQUIRE(png_image_finish_read(&image, nullptr, samples.data(), 0, nullptr) != 0);
  CHECK(siv::same_voxels(siv::read_slice_sequence(dir, params_with({2, 2, 1})), slice_of(v, 2)));
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (samples[i] != static_cast<std::uint16_t>(
                          v.value(static_cast<std::int64_t>(i % 19), static_cast<std::int64_t>(i / 19), 2)))
      FAIL("sample " << i << " reads " << samples[i]);
}

TEST_CASE("PNG rows are y from the top and columns are x", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_orientation");
  const int w = 5, h = 3;
  std::vector<std::uint8_t> pixels(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      pixels[static_cast<std::size_t>(y * w + x)] = static_cast<std::uint8_t>(10 * y + x);
  write_png_simple(dir / "a_1.png", w, h, PNG_FORMAT_GRAY, pixels);
  const siv::Volume v = siv::read_slice_sequence(dir, {});
  REQUIRE(v.size() == siv::Size3{w, h, 1});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) CHECK(v.value(x, y, 0) == 10 * y + x);
}

TEST_CASE("interlaced and low bit depth PNGs are decoded in full", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_interlaced");
  const siv::Volume v = make_ramp<std::uint16_t>({13, 11, 2});
  for (std::int64_t z = 0; z < 2; ++z) {
    std::vector<std::uint8_t> big_endian;
    for (std::int64_t y = 0; y < 11; ++y)
      for (std::int64_t x = 0; x < 13; ++x) {
        const auto s = static_cast<std::uint16_t>(v.value(x, y, z));
        big_endian.insert(big_endian.end(),
                          {static_cast<std::uint8_t>(s >> 8), static_cast<std::uint8_t>(s & 0xff)});
      }
    write_png_lowlevel(dir / ("i" + std::to_string(z) + ".png"), 13, 11, 16, PNG_INTERLACE_ADAM7, big_endian);
  }
  CHECK(siv::same_voxels(siv::read_slice_sequence(dir, {}), v));

  // 1-bit grey scales to 0 and 255 (libpng's expansion), interlaced too.
  const fs::path dir1 = siv::test::scratch_dir("slices_one_bit");
  std::vector<std::uint8_t> packed(2 * 10);  // 10 x 10 pixels, 2 bytes a row
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x)
      if ((x + 2 * y) % 3 == 0)
        packed[static_cast<std::size_t>(y * 2 + x / 8)] |= static_cast<std::uint8_t>(0x80 >> (x % 8));
  write_png_lowlevel(dir1 / "b7.png", 10, 10, 1, PNG_INTERLACE_ADAM7, packed);
  const siv::Volume bits = siv::read_slice_sequence(dir1, {});
  REQUIRE(bits.type() == siv::ScalarType::U8);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) CHECK(bits.value(x, y, 0) == ((x + 2 * y) % 3 == 0 ? 255 : 0));
}

TEST_CASE("grey+alpha PNGs ignore alpha, RGB PNGs with equal channels read as grey", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_grey_like");
  const int w = 4, h = 2;
  std::vector<std::uint8_t> ga, rgb;
  for (int i = 0; i < w * h; ++i) {
    ga.insert(ga.end(), {static_cast<std::uint8_t>(30 * i), static_cast<std::uint8_t>(255 - i)});
    rgb.insert(rgb.end(), 3, static_cast<std::uint8_t>(30 * i + 1));
  }
  write_png_simple(dir / "ga_0.png", w, h, PNG_FORMAT_GA, ga);
  write_png_simple(dir / "ga_1.png", w, h, PNG_FORMAT_RGB, rgb);
  const siv::Volume v = siv::read_slice_sequence(dir, {});
  REQUIRE(v.size() == siv::Size3{w, h, 2});
  for (int i = 0; i < w * h; ++i) {
    CHECK(v.value(i % w, i / w, 0) == 30 * i);
    CHECK(v.value(i % w, i / w, 1) == 30 * i + 1);
  }
}

TEST_CASE("TIFF slices in strips and tiles, 8 and 16 bit, read back bit-identical", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_tiff");
  const siv::Volume v8 = make_ramp<std::uint8_t>({40, 27, 3});
  const siv::Volume v16 = make_ramp<std::uint16_t>({40, 27, 3});
  struct Case {
    const char* name;
    const siv::Volume* volume;
    TiffLayout layout;
  };
  TiffLayout strips, tiles, tiles_lzw, big_endian_strips;
  tiles.tiled = true;
  tiles_lzw.tiled = true;
  tiles_lzw.tile_width = 32;
  tiles_lzw.compression = COMPRESSION_LZW;
  big_endian_strips.mode = "wb";
  big_endian_strips.compression = COMPRESSION_ADOBE_DEFLATE;
  const Case cases[] = {
      {"u8 strips", &v8, strips},         {"u8 tiles", &v8, tiles},
      {"u16 strips", &v16, strips},       {"u16 tiles", &v16, tiles},
      {"u16 tiles lzw", &v16, tiles_lzw}, {"u16 big-endian deflate strips", &v16, big_endian_strips}};
  for (const Case& c : cases) {
    SECTION(c.name) {
      for (std::int64_t z = 0; z < 3; ++z)
        write_tiff(dir / ("slice" + std::to_string(z + 10) + ".tif"), *c.volume, z, c.layout);
      const siv::Volume back = siv::read_slice_sequence(dir, {});
      CHECK(back.type() == c.volume->type());
      CHECK(siv::same_voxels(back, *c.volume));
    }
  }
}

TEST_CASE("TIFF signed 16-bit and float slices map to i16 and f32", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_tiff_types");
  SECTION("int16") {
    const siv::Volume v = make_ramp<std::int16_t>({9, 8, 2});
    for (std::int64_t z = 0; z < 2; ++z) write_tiff(dir / ("i" + std::to_string(z) + ".tiff"), v, z, {});
    const siv::Volume back = siv::read_slice_sequence(dir / "i%d.tiff", {});
    CHECK(back.type() == siv::ScalarType::I16);
    CHECK(siv::same_voxels(back, v));
  }
  SECTION("float32, tiled, big-endian") {
    const siv::Volume v = make_ramp<float>({20, 18, 2});
    TiffLayout layout;
    layout.tiled = true;
    layout.mode = "wb";
    for (std::int64_t z = 0; z < 2; ++z) write_tiff(dir / ("f" + std::to_string(z) + ".tif"), v, z, layout);
    const siv::Volume back = siv::read_slice_sequence(dir, {});
    CHECK(back.type() == siv::ScalarType::F32);
    CHECK(siv::same_voxels(back, v));
  }
}

TEST_CASE("only the first directory of a multi-page TIFF is read", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_tiff_pages");
  const siv::Volume v = make_ramp<std::uint8_t>({6, 5, 1});
  TiffLayout layout;
  layout.directories = 2;
  write_tiff(dir / "p0.tif", v, 0, layout);
  CHECK(siv::same_voxels(siv::read_slice_sequence(dir, {}), v));
}

TEST_CASE("a folder and a pattern list the same files, sorted by number", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_listing");
  const siv::Volume v = make_ramp<std::uint8_t>({3, 2, 12});
  siv::write_slice_sequence(v, dir / "img%02d.png");
  write_bytes(dir / "notes.txt", "not a slice");
  write_bytes(dir / "readme.png", "no number in the name: ignored in a folder");
  write_bytes(dir / ".hidden_07.png", "hidden: ignored");
  fs::create_directory(dir / "sub_3.png");  // a folder, not a file: ignored
  const auto by_folder = siv::list_slice_files(dir, {});
  const auto by_pattern = siv::list_slice_files(dir / "img%02d.png", {});
  REQUIRE(by_folder.size() == 12);
  CHECK(by_folder == by_pattern);
  CHECK(by_folder.front() == dir / "img00.png");
  CHECK(by_folder[2] == dir / "img02.png");
  CHECK(by_folder.back() == dir / "img11.png");  // 11 after 2: by number, as names would sort the same here
  // A pattern's width does not have to match the files' padding.
  CHECK(siv::list_slice_files(dir / "img%d.png", {}) == by_pattern);
  CHECK(siv::list_slice_files(dir / "img%05d.png", {}) == by_pattern);
}

TEST_CASE("numbers sort numerically, not as text", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_numeric_sort");
  const siv::Volume v = make_ramp<std::uint8_t>({2, 2, 11});
  siv::write_slice_sequence(v, dir / "s%d.png");  // s0 .. s10, unpadded
  CHECK(names(siv::list_slice_files(dir, {})) ==
        std::vector<std::string>{"s0.png", "s1.png", "s2.png", "s3.png", "s4.png", "s5.png", "s6.png",
                                 "s7.png", "s8.png", "s9.png", "s10.png"});
  CHECK(siv::same_voxels(siv::read_slice_sequence(dir, {}), v));
}

TEST_CASE("a selection picks exactly the slices numbered first..last every step", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_selection");
  const siv::Volume v = make_ramp<std::uint16_t>({4, 3, 10});
  siv::write_slice_sequence(v, dir / "z_%04d.png");
  struct Case {
    siv::SliceSelection selection;
    std::vector<std::int64_t> numbers;
  };
  const Case cases[] = {{{0, -1, 1}, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}},
                        {{2, 7, 1}, {2, 3, 4, 5, 6, 7}},
                        {{1, -1, 3}, {1, 4, 7}},
                        {{0, 9, 4}, {0, 4, 8}},
                        {{5, 5, 1}, {5}},
                        {{8, 100, 1}, {8, 9}},
                        {{3, 8, 10}, {3}}};
  for (const Case& c : cases) {
    INFO("selection " << c.selection.first << ".." << c.selection.last << " step " << c.selection.step);
    std::vector<std::string> expected;
    for (std::int64_t n : c.numbers) {
      char name[32];
      std::snprintf(name, sizeof name, "z_%04lld.png", static_cast<long long>(n));
      expected.push_back(name);
    }
    CHECK(names(siv::list_slice_files(dir, c.selection)) == expected);
    const siv::Volume back = siv::read_slice_sequence(dir / "z_%04d.png", params_with(c.selection));
    CHECK(siv::same_voxels(back, stack_of(v, c.numbers)));
  }
}

TEST_CASE("gaps in the numbering are allowed: the slices there are stacked in order", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_gaps");
  const siv::Volume v = make_ramp<std::uint8_t>({5, 4, 4});
  const std::int64_t numbers[] = {1, 2, 5, 9};
  for (std::int64_t k = 0; k < 4; ++k)
    siv::write_slice_sequence(slice_of(v, k), dir / ("tmp" + std::to_string(k) + "_%d.png"));
  for (std::int64_t k = 0; k < 4; ++k)
    fs::rename(dir / ("tmp" + std::to_string(k) + "_0.png"),
               dir / ("g" + std::to_string(numbers[k]) + ".png"));
  CHECK(names(siv::list_slice_files(dir, {})) ==
        std::vector<std::string>{"g1.png", "g2.png", "g5.png", "g9.png"});
  CHECK(siv::same_voxels(siv::read_slice_sequence(dir, {}), v));
  // The step counts numbers, not files: 1, 3, 5, 7, 9 of which 1, 5 and 9 exist.
  CHECK(names(siv::list_slice_files(dir, {1, -1, 2})) ==
        std::vector<std::string>{"g1.png", "g5.png", "g9.png"});
  CHECK(siv::same_voxels(siv::read_slice_sequence(dir, params_with({1, -1, 2})), stack_of(v, {0, 2, 3})));
  REQUIRE_THROWS_WITH(siv::list_slice_files(dir, {6, 8, 1}),
                      Contains(dir.string()) && Contains("slices") && Contains("numbered 1..9"));
}

TEST_CASE("bad PNG slices name the file and the field", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_bad_png");
  const siv::Volume v = make_ramp<std::uint8_t>({16, 12, 3});
  siv::write_slice_sequence(v, dir / "b_%02d.png");
  const fs::path bad = dir / "b_01.png";

  SECTION("truncated") {
    const auto bytes = siv::read_file(bad);
    siv::write_file_atomic(bad, std::span(bytes).first(bytes.size() / 2));
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}),
                        Contains(bad.string()) && Contains("image data") && Contains("truncated"));
  }
  SECTION("truncated inside the header") {
    const auto bytes = siv::read_file(bad);
    siv::write_file_atomic(bad, std::span(bytes).first(20));
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}), Contains(bad.string()) && Contains("header"));
  }
  SECTION("not a PNG at all") {
    write_bytes(bad, "GIF89a this is no PNG");
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}),
                        Contains(bad.string()) && Contains("signature") && Contains("not a PNG"));
  }
  SECTION("an empty file") {
    write_bytes(bad, "");
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}), Contains(bad.string()) && Contains("signature"));
  }
  SECTION("a corrupt byte in the pixel data") {
    auto bytes = siv::read_file(bad);
    bytes[bytes.size() - 30] ^= std::byte{0xff};  // inside the IDAT stream or its CRC
    siv::write_file_atomic(bad, bytes);
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}), Contains(bad.string()) && Contains("image data"));
  }
  SECTION("colour") {
    std::vector<std::uint8_t> rgb(16 * 12 * 3, 100);
    rgb[3 * (2 * 16 + 5) + 1] = 101;  // x = 5, y = 2 is not grey
    write_png_simple(bad, 16, 12, PNG_FORMAT_RGB, rgb);
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}), Contains(bad.string()) && Contains("color type") &&
                                                               Contains("RGB") && Contains("x = 5, y = 2"));
  }
  SECTION("another size") {
    siv::write_slice_sequence(make_ramp<std::uint8_t>({16, 11, 1}), dir / "other_%d.png");
    fs::rename(dir / "other_0.png", bad);
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}),
                        Contains(bad.string()) && Contains(": size:") && Contains("16x11") &&
                            Contains((dir / "b_00.png").string() + " (16x12, 8-bit)"));
  }
  SECTION("another bit depth") {
    siv::write_slice_sequence(make_ramp<std::uint16_t>({16, 12, 1}), dir / "other_%d.png");
    fs::rename(dir / "other_0.png", bad);
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}), Contains(bad.string()) && Contains("bit depth") &&
                                                               Contains("16-bit") &&
                                                               Contains("(16x12, 8-bit)"));
  }
}

TEST_CASE("bad TIFF slices name the file and the field", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_bad_tiff");
  const siv::Volume v = make_ramp<std::uint16_t>({10, 6, 2});
  write_tiff(dir / "t0.tif", v, 0, {});
  const fs::path bad = dir / "t1.tif";
  SECTION("RGB") {
    TiffLayout rgb;
    rgb.samples = 3;
    write_tiff(bad, v, 1, rgb);
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}),
                        Contains(bad.string()) && Contains("samples per pixel") && Contains("3"));
  }
  SECTION("not a TIFF") {
    write_bytes(bad, std::string("II*\0garbage", 11));
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}),
                        Contains(bad.string()) && Contains("header") && Contains("libtiff"));
  }
  SECTION("truncated") {
    write_tiff(bad, v, 1, {});
    const auto bytes = siv::read_file(bad);
    siv::write_file_atomic(bad, std::span(bytes).first(bytes.size() - 40));  // the directory sits at the end
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}), Contains(bad.string()));
  }
  SECTION("another sample type") {
    write_tiff(bad, make_ramp<std::int16_t>({10, 6, 2}), 1, {});
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}),
                        Contains(bad.string()) && Contains("bit depth") && Contains("16-bit signed"));
  }
  SECTION("PNG and TIFF slices in one folder are two series") {
    siv::write_slice_sequence(slice_of(v, 1), dir / "t%d.png");
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}), Contains(dir.string()) && Contains("slices") &&
                                                               Contains("t#.png (1 file)") &&
                                                               Contains("t#.tif (1 file)"));
  }
}

TEST_CASE("bad folders, patterns and selections name the folder and the field", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_bad_listing");
  SECTION("empty folder") {
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}), Contains(dir.string()) && Contains("slices"));
  }
  SECTION("nothing matches the pattern") {
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir / "s%03d.png", {}),
                        Contains((dir / "s%03d.png").string()) && Contains("slices") && Contains("no file"));
  }
  SECTION("the pattern's folder does not exist") {
    REQUIRE_THROWS_WITH(siv::list_slice_files(dir / "nowhere" / "s%03d.png", {}),
                        Contains("nowhere") && Contains("pattern"));
  }
  SECTION("a path that is neither a folder nor a pattern") {
    REQUIRE_THROWS_WITH(siv::list_slice_files(dir / "s001.png", {}),
                        Contains("s001.png") && Contains("pattern"));
  }
  SECTION("two conversions, or an unsupported one") {
    REQUIRE_THROWS_WITH(siv::list_slice_files(dir / "s%d_%d.png", {}),
                        Contains("pattern") && Contains("more than one"));
    REQUIRE_THROWS_WITH(siv::list_slice_files(dir / "s%s.png", {}), Contains("pattern") && Contains("'%s'"));
    REQUIRE_THROWS_WITH(siv::list_slice_files(dir / "s%3d.png", {}),
                        Contains("pattern") && Contains("'%3d'"));
    REQUIRE_THROWS_WITH(siv::list_slice_files(dir / "s%03d.jpg", {}),
                        Contains("pattern") && Contains(".png"));
  }
  SECTION("duplicate numbers") {
    const siv::Volume v = make_ramp<std::uint8_t>({2, 2, 2});
    siv::write_slice_sequence(v, dir / "a%02d.png");
    fs::copy_file(dir / "a01.png", dir / "a1.png");  // number 1 twice
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}), Contains(dir.string()) && Contains("slices") &&
                                                               Contains("appears twice") &&
                                                               Contains("a01.png") && Contains("a1.png"));
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir / "a%d.png", {}), Contains("appears twice"));
  }
  SECTION("several series in one folder") {
    const siv::Volume v = make_ramp<std::uint8_t>({2, 2, 2});
    siv::write_slice_sequence(v, dir / "ct_%02d.png");
    siv::write_slice_sequence(v, dir / "mask_%02d.png");
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}), Contains(dir.string()) && Contains("slices") &&
                                                               Contains("ct_#.png (2 files)") &&
                                                               Contains("mask_#.png (2 files)"));
    CHECK(siv::read_slice_sequence(dir / "mask_%02d.png", {}).size() == siv::Size3{2, 2, 2});
  }
  SECTION("a number too large") {
    write_bytes(dir / "s99999999999999999999999.png", "");
    REQUIRE_THROWS_WITH(siv::list_slice_files(dir, {}),
                        Contains("s99999999999999999999999.png") && Contains("slice number"));
  }
  SECTION("bad selections") {
    siv::write_slice_sequence(make_ramp<std::uint8_t>({2, 2, 3}), dir / "s%d.png");
    for (const siv::SliceSelection s : {siv::SliceSelection{0, -1, 0}, siv::SliceSelection{0, -1, -2},
                                        siv::SliceSelection{3, 2, 1}, siv::SliceSelection{-1, 2, 1}}) {
      INFO("selection " << s.first << ".." << s.last << " step " << s.step);
      REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, params_with(s)),
                          Contains(dir.string()) && Contains("slices"));
    }
    REQUIRE_THROWS_WITH(
        siv::read_slice_sequence(dir, params_with({5, -1, 1})),
        Contains(dir.string()) && Contains("slices") && Contains("no slice numbered 5..highest"));
  }
}

TEST_CASE("a volume over the memory limit is refused before the slices are decoded", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_memory");
  siv::write_slice_sequence(make_ramp<std::uint16_t>({64, 64, 4}), dir / "m%d.png");
  write_bytes(dir / "m2.png", "corrupt: would fail if it were decoded");
  siv::ReadOptions small;
  small.max_volume_bytes = 64 * 64 * 2 * 4 - 1;
  REQUIRE_THROWS_AS(siv::read_slice_sequence(dir, {}, small), siv::ResourceError);
  REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}, small),
                      Contains((dir / "m0.png").string()) && Contains("size") && Contains("limit"));
  small.max_volume_bytes += 1;  // exactly enough: now the corrupt slice is reached
  REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, {}, small), Contains((dir / "m2.png").string()));
}

TEST_CASE("spacing must be finite and positive", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_spacing");
  siv::write_slice_sequence(make_ramp<std::uint8_t>({2, 2, 2}), dir / "s%d.png");
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 0.0, -1.0}) {
    siv::SliceSequenceParams params;
    params.spacing_mm.z() = bad;
    INFO("spacing " << bad);
    REQUIRE_THROWS_WITH(siv::read_slice_sequence(dir, params), Contains(dir.string()) && Contains("spacing"));
  }
}

TEST_CASE("writing slices refuses types PNG cannot hold and bad patterns", "[slices]") {
  const fs::path dir = siv::test::scratch_dir("slices_write_bad");
  REQUIRE_THROWS_WITH(siv::write_slice_sequence(make_ramp<float>({2, 2, 2}), dir / "s%d.png"),
                      Contains("s%d.png") && Contains("type") && Contains("float32"));
  REQUIRE_THROWS_WITH(siv::write_slice_sequence(make_ramp<std::int16_t>({2, 2, 2}), dir / "s%d.png"),
                      Contains("type") && Contains("int16"));
  REQUIRE_THROWS_WITH(siv::write_slice_sequence(make_ramp<std::uint8_t>({2, 2, 2}), dir / "s.png"),
                      Contains("pattern"));
  REQUIRE_THROWS_WITH(siv::write_slice_sequence(make_ramp<std::uint8_t>({2, 2, 2}), dir / "s%d.tif"),
                      Contains("pattern") && Contains(".png"));
  CHECK(siv::test::list_dir(dir).empty());
  REQUIRE_THROWS_AS(
      siv::write_slice_sequence(make_ramp<std::uint8_t>({2, 2, 2}), dir / "missing" / "s%d.png"),
      siv::IoError);
}
