// Image files: EXR round trips with AOVs and metadata, OCIO display output, sRGB decoding, safe failed writes.
#include <gtest/gtest.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "host/image/image_io.h"

namespace fs = std::filesystem;
using namespace lc;

namespace {

// A fresh directory per test, removed afterwards.
class ImageIoTest : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("lc_image_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string file(const std::string& name) const { return (dir_ / name).string(); }
    std::vector<std::string> listDir() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
    fs::path dir_;
};

Image constantImage(int w, int h, float r, float g, float b) {
    Image img;
    img.width = w;
    img.height = h;
    img.channelNames = {"R", "G", "B"};
    for (int i = 0; i < w * h; ++i) img.pixels.insert(img.pixels.end(), {r, g, b});
    return img;
}

std::string fileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
}

float srgbEncode(float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f; }
float srgbDecode(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

// Writes an integer image directly through OpenImageIO (formats writeImage does not produce).
template <typename T>
void writeRaw(const std::string& path, int w, int h, int nc, OIIO::TypeDesc type, const std::vector<T>& data) {
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(path, OIIO::ImageSpec(w, h, nc, type)));
    ASSERT_TRUE(out->write_image(type, data.data()));
    ASSERT_TRUE(out->close());
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_F(ImageIoTest, ExrRoundTripKeepsAovsAndMetadata) {
    Image img;
    img.width = 7;
    img.height = 5;
    img.channelNames = {"R", "G", "B", "cutsize", "depth"};
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            float r = 0.01f + 0.37f * float(x) + 1.3f * float(y);
            img.pixels.insert(img.pixels.end(), {r, 0.5f * r, 123.456f * float(x + 1), float(x * 1000 + y) + 0.25f,
                                                 1e-7f * float(y + 1) + 3.14159265f});
        }
    OutputSettings settings;
    settings.metadata = {{"Software", "lightcuts test"}, {"lc_scene", "cornell-box.pbrt"}, {"lc_spp", "16"}};
    std::string path = file("out.exr");
    writeImage(path, img, settings);

    std::map<std::string, std::string> meta;
    Image back = readImage(path, &meta);
    ASSERT_EQ(back.width, img.width);
    ASSERT_EQ(back.height, img.height);
    ASSERT_EQ(back.channels(), 5);
    // OpenEXR stores channels sorted by name; compare by name.
    for (int c = 0; c < 5; ++c) {
        const std::string& name = img.channelNames[size_t(c)];
        auto it = std::find(back.channelNames.begin(), back.channelNames.end(), name);
        ASSERT_NE(it, back.channelNames.end()) << name;
        int bc = int(it - back.channelNames.begin());
        bool isColor = c < 3;
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x) {
                float v = img.at(x, y, c), r = back.at(x, y, bc);
                if (isColor)
                    EXPECT_NEAR(r, v, std::abs(v) * 0x1p-11f) << name;  // half: 11 significant bits
                else
                    EXPECT_EQ(r, v) << name;  // float AOVs are exact
            }
    }
    EXPECT_EQ(meta["Software"], "lightcuts test");
    EXPECT_EQ(meta["lc_scene"], "cornell-box.pbrt");
    EXPECT_EQ(meta["lc_spp"], "16");

    // The stored per-channel formats: half colour, float AOVs.
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in);
    const OIIO::ImageSpec& spec = in->spec();
    for (int c = 0; c < spec.nchannels; ++c) {
        bool color = spec.channelnames[size_t(c)] == "R" || spec.channelnames[size_t(c)] == "G" ||
                     spec.channelnames[size_t(c)] == "B";
        EXPECT_EQ(spec.channelformat(c), color ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT)
            << spec.channelnames[size_t(c)];
    }
    // readImageRGB of the EXR gives the colour channels undecoded even when asked to decode.
    Image rgb = readImageRGB(path, true);
    ASSERT_EQ(rgb.channels(), 3);
    EXPECT_NEAR(rgb.at(3, 2, 0), img.at(3, 2, 0), img.at(3, 2, 0) * 0x1p-11f);
    EXPECT_NEAR(rgb.at(3, 2, 2), img.at(3, 2, 2), img.at(3, 2, 2) * 0x1p-11f);
    EXPECT_EQ(listDir(), std::vector<std::string>{"out.exr"});
}

// pbrt-v4's "savefp16" false: colour as float, every bit kept (0.1 is not a half: it would come back 0.099976).
TEST_F(ImageIoTest, ExrColorAsFloatKeepsEveryBit) {
    Image img = constantImage(3, 2, 0.1f, 1e-7f, 65520.f);
    OutputSettings fp32;
    fp32.exrColorAsHalf = false;
    writeImage(file("f.exr"), img, fp32);
    writeImage(file("h.exr"), img, OutputSettings());
    Image f = readImage(file("f.exr")), h = readImage(file("h.exr"));
    ASSERT_EQ(f.pixels.size(), img.pixels.size());
    for (size_t i = 0; i < img.pixels.size(); ++i) EXPECT_EQ(f.pixels[i], img.pixels[i]) << i;
    EXPECT_NE(h.pixels[0], 0.1f);  // half: rounded
    EXPECT_NEAR(h.pixels[0], 0.1f, 1e-4f);
}

TEST_F(ImageIoTest, PngMidGreyThroughStandardView) {
    std::string path = file("grey.png");
    OutputSettings settings;
    settings.display = "sRGB";
    settings.view = "Standard";
    writeImage(path, constantImage(4, 3, 0.18f, 0.18f, 0.18f), settings);
    Image back = readImage(path);
    ASSERT_EQ(back.channels(), 3);
    int expected = int(std::lround(srgbEncode(0.18f) * 255));
    EXPECT_EQ(expected, 118);
    for (float v : back.pixels) EXPECT_EQ(int(std::lround(v * 255)), 118);

    // Defaults: the config's default display (sRGB) and view (Standard) give the same bytes.
    std::string def = file("default.png");
    writeImage(def, constantImage(4, 3, 0.18f, 0.18f, 0.18f), OutputSettings{});
    EXPECT_EQ(fileBytes(def), fileBytes(path));

    // Raw view: scene values quantized unchanged.
    settings.view = "Raw";
    writeImage(path, constantImage(2, 2, 0.18f, 0.5f, 1.0f), settings);
    back = readImage(path);
    EXPECT_EQ(int(std::lround(back.at(1, 1, 0) * 255)), 46);
    EXPECT_EQ(int(std::lround(back.at(1, 1, 1) * 255)), 128);
    EXPECT_EQ(int(std::lround(back.at(1, 1, 2) * 255)), 255);
}

TEST_F(ImageIoTest, DisplayP3ConvertsPrimaries) {
    // Pure Rec.709 red in P3 is (0.8225, 0.0332, 0.0171) linear (from the published primaries), then sRGB-encoded.
    std::string path = file("p3.png");
    OutputSettings settings;
    settings.display = "Display P3";
    writeImage(path, constantImage(2, 2, 1.f, 0.f, 0.f), settings);
    Image back = readImage(path);
    EXPECT_EQ(int(std::lround(back.at(0, 0, 0) * 255)), int(std::lround(srgbEncode(0.82246f) * 255)));
    EXPECT_EQ(int(std::lround(back.at(0, 0, 1) * 255)), int(std::lround(srgbEncode(0.03319f) * 255)));
    EXPECT_EQ(int(std::lround(back.at(0, 0, 2) * 255)), int(std::lround(srgbEncode(0.01708f) * 255)));
    // Grey is unchanged by the primaries matrix.
    writeImage(path, constantImage(2, 2, 0.18f, 0.18f, 0.18f), settings);
    back = readImage(path);
    EXPECT_EQ(int(std::lround(back.at(1, 0, 1) * 255)), 118);
}

TEST_F(ImageIoTest, PngClampsNanAndOutOfRange) {
    Image img = constantImage(3, 1, 0, 0, 0);
    float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    img.pixels = {nan, -1.f, 5.f, inf, -inf, 0.f, 1.f, nan, 0.5f};
    std::string path = file("clamp.png");
    OutputSettings settings;
    settings.view = "Raw";
    writeImage(path, img, settings);
    Image back = readImage(path);
    std::vector<int> bytes;
    for (float v : back.pixels) bytes.push_back(int(std::lround(v * 255)));
    EXPECT_EQ(bytes, (std::vector<int>{0, 0, 255, 255, 0, 0, 255, 0, 128}));
}

TEST_F(ImageIoTest, JpegAndTiffWrite) {
    OutputSettings settings;
    settings.metadata = {{"lc_scene", "test.pbrt"}};
    for (const char* name : {"a.jpg", "a.JPEG", "a.tif"}) {
        std::string path = file(name);
        writeImage(path, constantImage(8, 8, 0.18f, 0.18f, 0.18f), settings);
        std::map<std::string, std::string> meta;
        Image back = readImage(path, &meta);
        ASSERT_EQ(back.width, 8) << name;
        EXPECT_NEAR(back.at(4, 4, 1) * 255, 118, 1.5) << name;  // JPEG is lossy by a level or so
        EXPECT_NE(meta["ImageDescription"].find("lc_scene: test.pbrt"), std::string::npos) << name;
    }
}

TEST_F(ImageIoTest, PngKeepsMetadataAsText) {
    std::string path = file("meta.png");
    OutputSettings settings;
    settings.metadata = {{"lc_scene", "killeroos.pbrt"}, {"Software", "lightcuts"}};
    writeImage(path, constantImage(2, 2, 0.5f, 0.5f, 0.5f), settings);
    std::map<std::string, std::string> meta;
    readImage(path, &meta);
    EXPECT_EQ(meta["lc_scene"], "killeroos.pbrt");
    EXPECT_EQ(meta["Software"], "lightcuts");
}

TEST_F(ImageIoTest, ReadsSrgbPngAsLinear) {
    // 8-bit RGB written through the Raw view: bytes are exactly round(v * 255).
    std::string path = file("tex.png");
    OutputSettings settings;
    settings.view = "Raw";
    Image img = constantImage(2, 1, 0.f, 0.f, 0.f);
    img.pixels = {0.5f, 0.02f, 1.f, 0.25f, 0.75f, 0.f};
    writeImage(path, img, settings);
    Image lin = readImageRGB(path, true), enc = readImageRGB(path, false);
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        float byte = std::round(img.pixels[i] * 255) / 255;
        EXPECT_NEAR(enc.pixels[i], byte, 1e-6f);
        EXPECT_NEAR(lin.pixels[i], srgbDecode(byte), 1e-6f);
    }
    EXPECT_NEAR(lin.pixels[0], 0.21586f, 1e-4f);  // sRGB 128/255
}

TEST_F(ImageIoTest, ChannelCountsExpandToRgb) {
    // Gray, gray + alpha (8-bit) and 16-bit RGBA: gray replicated, alpha dropped, all sRGB-decoded.
    std::string gray = file("gray.png"), ga = file("ga.png"), rgba = file("rgba16.png");
    writeRaw<uint8_t>(gray, 2, 1, 1, OIIO::TypeDesc::UINT8, {64, 200});
    writeRaw<uint8_t>(ga, 1, 1, 2, OIIO::TypeDesc::UINT8, {100, 255});
    writeRaw<uint16_t>(rgba, 1, 1, 4, OIIO::TypeDesc::UINT16, {0, 32768, 65535, 65535});
    Image g = readImageRGB(gray, true);
    ASSERT_EQ(g.channels(), 3);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(g.at(0, 0, c), srgbDecode(64 / 255.f), 1e-6f);
        EXPECT_NEAR(g.at(1, 0, c), srgbDecode(200 / 255.f), 1e-6f);
    }
    Image a = readImageRGB(ga, true);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.at(0, 0, c), srgbDecode(100 / 255.f), 1e-6f);
    Image r = readImageRGB(rgba, true);
    ASSERT_EQ(r.channels(), 3);
    EXPECT_NEAR(r.at(0, 0, 0), 0.f, 1e-7f);
    EXPECT_NEAR(r.at(0, 0, 1), srgbDecode(32768 / 65535.f), 1e-6f);
    EXPECT_NEAR(r.at(0, 0, 2), 1.f, 1e-6f);
}

TEST_F(ImageIoTest, FloatFormatsAreNeverDecoded) {
    // PFM and HDR hold linear floats; srgbDecode must not touch them.
    std::vector<float> data = {0.5f, 0.25f, 2.f, 0.125f, 4.f, 0.75f, 1.5f, 0.f, 3.f, 0.0625f, 8.f, 0.375f};
    // OpenImageIO reads PFM but does not write it: write one by hand (little-endian, rows bottom to top).
    std::string pfm = file("a.pfm");
    {
        std::ofstream out(pfm, std::ios::binary);
        out << "PF\n2 2\n-1.0\n";
        for (int y = 1; y >= 0; --y)
            out.write(reinterpret_cast<const char*>(&data[size_t(y) * 6]), 6 * sizeof(float));
    }
    Image p = readImageRGB(pfm, true);
    ASSERT_EQ(p.width, 2);
    ASSERT_EQ(p.height, 2);
    EXPECT_EQ(p.pixels, data);
    std::string hdr = file("a.hdr");
    writeRaw<float>(hdr, 2, 2, 3, OIIO::TypeDesc::FLOAT, data);
    Image h = readImageRGB(hdr, true);
    ASSERT_EQ(h.pixels.size(), data.size());
    // RGBE shares one exponent per pixel: the error is bounded by the pixel's largest component / 128.
    for (size_t i = 0; i < data.size(); ++i) {
        size_t px = i / 3 * 3;
        float maxc = std::max(data[px], std::max(data[px + 1], data[px + 2]));
        EXPECT_NEAR(h.pixels[i], data[i], maxc / 128) << i;
    }
}

TEST_F(ImageIoTest, ReadErrorsNameTheFile) {
    std::string missing = file("missing.png");
    EXPECT_NE(errorOf([&] { readImageRGB(missing, true); }).find(missing), std::string::npos);
    std::string junk = file("junk.png");
    writeBytes(junk, "this is not a png file");
    std::string err = errorOf([&] { readImageRGB(junk, true); });
    EXPECT_NE(err.find(junk), std::string::npos) << err;
}

// Headers that claim more pixels than memory holds are refused before the allocation (an 8-byte PPM body
// would otherwise make readRaw allocate 120 GB of floats), and still name the file.
TEST_F(ImageIoTest, HugeClaimedSizesAreRefusedBeforeAllocating) {
    for (const char* dims : {"100000 100000", "2000000000 2000000000"}) {
        std::string path = file("huge.ppm");
        writeBytes(path, std::string("P6\n") + dims + "\n255\n12345678");
        std::string err = errorOf([&] { readImageRGB(path, true); });
        EXPECT_NE(err.find(path), std::string::npos) << err;
        if (std::string(dims) == "100000 100000") {
            EXPECT_NE(err.find("100000x100000 pixels of 3 channels would take 114440 MiB"), std::string::npos)
                << err;
        }
    }
}

TEST_F(ImageIoTest, FailedWritesLeaveTargetUntouched) {
    std::string target = file("keep.png");
    const std::string original = "previous render bytes";
    writeBytes(target, original);
    Image img = constantImage(2, 2, 0.5f, 0.5f, 0.5f);

    // Unknown view: fails before anything is written.
    OutputSettings bad;
    bad.view = "NoSuchView";
    EXPECT_THROW(writeImage(target, img, bad), std::runtime_error);
    // Inconsistent pixel count.
    Image broken = img;
    broken.pixels.pop_back();
    EXPECT_THROW(writeImage(target, broken, OutputSettings{}), std::runtime_error);
    // Missing OCIO config file.
    OutputSettings noConfig;
    noConfig.ocioConfig = file("missing.ocio");
    std::string err = errorOf([&] { writeImage(target, img, noConfig); });
    EXPECT_NE(err.find("missing.ocio"), std::string::npos) << err;
    EXPECT_EQ(fileBytes(target), original);
    EXPECT_EQ(listDir(), std::vector<std::string>{"keep.png"});

    // Unknown extension: the error lists the supported ones.
    err = errorOf([&] { writeImage(file("keep.bmp"), img, OutputSettings{}); });
    for (const char* ext : {".exr", ".png", ".jpg", ".tif"}) EXPECT_NE(err.find(ext), std::string::npos) << err;

    // A folder that does not exist.
    EXPECT_THROW(writeImage(file("no/such/dir/out.exr"), img, OutputSettings{}), std::runtime_error);

    // The target is a folder: the temporary is fully written, the rename fails, and the temporary is removed.
    fs::create_directory(file("isdir.exr"));
    EXPECT_THROW(writeImage(file("isdir.exr"), img, OutputSettings{}), std::runtime_error);
    EXPECT_TRUE(fs::is_directory(file("isdir.exr")));
    EXPECT_EQ(listDir(), (std::vector<std::string>{"isdir.exr", "keep.png"}));
    EXPECT_EQ(fileBytes(target), original);

    // A good write replaces the target.
    writeImage(target, img, OutputSettings{});
    EXPECT_NE(fileBytes(target), original);
    EXPECT_EQ(readImage(target).width, 2);
}

TEST_F(ImageIoTest, UnknownDisplayOrViewListsNames) {
    Image img = constantImage(1, 1, 0.5f, 0.5f, 0.5f);
    OutputSettings s;
    s.display = "Rec.2100-PQ";
    std::string err = errorOf([&] { writeImage(file("a.png"), img, s); });
    EXPECT_NE(err.find("Rec.2100-PQ"), std::string::npos) << err;
    EXPECT_NE(err.find("\"sRGB\""), std::string::npos) << err;
    EXPECT_NE(err.find("\"Display P3\""), std::string::npos) << err;
    s.display = "sRGB";
    s.view = "Filmic";
    err = errorOf([&] { writeImage(file("a.png"), img, s); });
    EXPECT_NE(err.find("Filmic"), std::string::npos) << err;
    EXPECT_NE(err.find("\"Standard\""), std::string::npos) << err;
    EXPECT_NE(err.find("\"Raw\""), std::string::npos) << err;
}

TEST_F(ImageIoTest, ShippedConfigAndOcioEnvironment) {
    std::string shipped = defaultOcioConfigPath();
    ASSERT_FALSE(shipped.empty());
    EXPECT_TRUE(fs::is_regular_file(shipped));

    // A config of our own through $OCIO: its only display halves the values ("Half" view).
    std::string cfg = file("half.ocio");
    writeBytes(cfg,
               "ocio_profile_version: 2\n"
               "roles: {default: lin, scene_linear: lin, data: lin}\n"
               "file_rules:\n  - !<Rule> {name: Default, colorspace: default}\n"
               "displays:\n  Test:\n    - !<View> {name: Half, colorspace: half}\n"
               "colorspaces:\n"
               "  - !<ColorSpace> {name: lin}\n"
               "  - !<ColorSpace>\n    name: half\n"
               "    from_scene_reference: !<MatrixTransform> {matrix: [0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, "
               "0, 0, 0, 1]}\n");
    const char* old = std::getenv("OCIO");
    std::string saved = old ? old : "";
    ::setenv("OCIO", cfg.c_str(), 1);
    std::string path = file("env.png");
    std::string err = errorOf([&] { writeImage(path, constantImage(1, 1, 0.8f, 0.4f, 0.9f), OutputSettings{}); });
    if (old)
        ::setenv("OCIO", saved.c_str(), 1);
    else
        ::unsetenv("OCIO");
    ASSERT_EQ(err, "");
    Image back = readImage(path);
    EXPECT_EQ(int(std::lround(back.at(0, 0, 0) * 255)), 102);
    EXPECT_EQ(int(std::lround(back.at(0, 0, 1) * 255)), 51);
    EXPECT_EQ(int(std::lround(back.at(0, 0, 2) * 255)), 115);

    // An explicit config wins over $OCIO.
    ::setenv("OCIO", cfg.c_str(), 1);
    OutputSettings explicitConfig;
    explicitConfig.ocioConfig = shipped;
    err = errorOf([&] { writeImage(path, constantImage(1, 1, 0.18f, 0.18f, 0.18f), explicitConfig); });
    if (old)
        ::setenv("OCIO", saved.c_str(), 1);
    else
        ::unsetenv("OCIO");
    ASSERT_EQ(err, "");
    EXPECT_EQ(int(std::lround(readImage(path).at(0, 0, 0) * 255)), 118);
}

TEST_F(ImageIoTest, WideGamutScenesAreConvertedForDisplay) {
    // A Rec.709 colour re-expressed in Rec.2020 with the ITU-R BT.2087 matrix (published to 4 digits) must
    // display like the Rec.709 original; grey must stay grey in Rec.2020 and ACES2065-1 (white-preserving).
    const float m[3][3] = {{0.6274f, 0.3293f, 0.0433f}, {0.0691f, 0.9195f, 0.0114f}, {0.0164f, 0.0880f, 0.8956f}};
    const float c709[3] = {0.5f, 0.2f, 0.1f};
    float c2020[3];
    for (int i = 0; i < 3; ++i) c2020[i] = m[i][0] * c709[0] + m[i][1] * c709[1] + m[i][2] * c709[2];
    OutputSettings s709, s2020, sAces;
    s2020.colorSpace = "Linear Rec.2020";
    sAces.colorSpace = "ACES2065-1";
    writeImage(file("709.png"), constantImage(1, 1, c709[0], c709[1], c709[2]), s709);
    writeImage(file("2020.png"), constantImage(1, 1, c2020[0], c2020[1], c2020[2]), s2020);
    Image a = readImage(file("709.png")), b = readImage(file("2020.png"));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.pixels[size_t(c)] * 255, b.pixels[size_t(c)] * 255, 1.0) << c;
    // Sanity: the Rec.2020 coordinates differ enough that skipping the conversion would be visible.
    EXPECT_GT(std::abs(srgbEncode(c2020[0]) - srgbEncode(c709[0])) * 255, 10);

    for (const OutputSettings* s : {&s2020, &sAces}) {
        writeImage(file("grey.png"), constantImage(1, 1, 0.18f, 0.18f, 0.18f), *s);
        for (float v : readImage(file("grey.png")).pixels) EXPECT_EQ(int(std::lround(v * 255)), 118);
    }
    OutputSettings bad;
    bad.colorSpace = "ProPhoto";
    std::string err = errorOf([&] { writeImage(file("x.png"), constantImage(1, 1, 0, 0, 0), bad); });
    EXPECT_NE(err.find("\"Linear Rec.2020\""), std::string::npos) << err;
    EXPECT_NE(err.find("\"ACES2065-1\""), std::string::npos) << err;
}
