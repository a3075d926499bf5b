#include "io/image_files.h"

#include <gtest/gtest.h>
// Debian libstb ships the decoder compiled in libstb too; used only to check pixel values.
#include <stb/stb_image.h>

#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <system_error>
#include <vector>

namespace fs = std::filesystem;

namespace {

// A fresh directory per test, removed afterwards even when the test fails.
class ImageFilesTest : public ::testing::Test {
protected:
    void SetUp() override {
        std::random_device device;
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("shadelab_io_" + std::string(info->name()) + "_" + std::to_string(device()) + std::to_string(device()));
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }

    fs::path dir_;
};

std::vector<char> file_chars(const std::string& path) {
    std::ifstream file(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

std::uint32_t big_endian_u32(const std::vector<char>& bytes, std::size_t at) {
    std::uint32_t value = 0;
    for (std::size_t i = 0; i < 4; ++i) value = (value << 8) | static_cast<std::uint8_t>(bytes[at + i]);
    return value;
}

// Asserts that `f` throws IoError whose message contains `needle`.
template <class F>
void expect_io_error_naming(F&& f, const std::string& needle) {
    try {
        f();
        ADD_FAILURE() << "expected io::IoError mentioning " << needle;
    } catch (const io::IoError& e) {
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
}

double srgb_formula(double x) { return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055; }

TEST_F(ImageFilesTest, ExrRoundTripIsBitExact) {
    const int width = 7, height = 5;  // odd sizes catch row/column mix-ups
    const std::size_t pixels = width * height;
    const std::vector<std::string> names = {"R", "P.X", "P.Y", "albedo.R", "shininess", "A"};

    std::mt19937 rng(1234);
    std::uniform_real_distribution<float> dist(-1000.0f, 1000.0f);
    std::vector<io::ExrChannel> channels;
    for (const std::string& name : names) {
        io::ExrChannel channel{name, std::vector<float>(pixels)};
        for (float& v : channel.values) v = dist(rng);
        channels.push_back(std::move(channel));
    }
    // Values that lossy or half-float paths would mangle.
    channels[0].values[0] = std::numeric_limits<float>::max();
    channels[0].values[1] = std::numeric_limits<float>::denorm_min();
    channels[0].values[2] = -0.0f;
    channels[0].values[3] = 1.0f + std::numeric_limits<float>::epsilon();
    channels[0].values[4] = 1e-30f;
    // Unique per-pixel index to prove orientation (top row first).
    for (std::size_t i = 0; i < pixels; ++i) channels[1].values[i] = static_cast<float>(i);

    const std::string file = path("round_trip.exr");
    io::write_exr(file, width, height, channels);
    EXPECT_FALSE(fs::exists(file + ".partial"));

    const io::ExrImage image = io::read_exr(file);
    EXPECT_EQ(image.width, width);
    EXPECT_EQ(image.height, height);
    ASSERT_EQ(image.channels.size(), names.size());
    for (const io::ExrChannel& written : channels) {
        const io::ExrChannel* read = image.find(written.name);
        ASSERT_NE(read, nullptr) << written.name;
        ASSERT_EQ(read->values.size(), pixels);
        for (std::size_t i = 0; i < pixels; ++i) {
            EXPECT_EQ(std::bit_cast<std::uint32_t>(read->values[i]), std::bit_cast<std::uint32_t>(written.values[i]))
                << written.name << "[" << i << "] " << read->values[i] << " vs " << written.values[i];
        }
    }
    EXPECT_EQ(image.find("missing"), nullptr);
}

TEST_F(ImageFilesTest, ReadMissingFileThrowsNamingPath) {
    const std::string file = path("does_not_exist.exr");
    expect_io_error_naming([&] { io::read_exr(file); }, file);
}

TEST_F(ImageFilesTest, ReadNonExrFileThrowsNamingPath) {
    const std::string file = path("not_an.exr");
    std::ofstream(file) << "definitely not OpenEXR";
    expect_io_error_naming([&] { io::read_exr(file); }, file);
}

TEST_F(ImageFilesTest, WriteToUnwritablePathThrows) {
    // A regular file used as a directory: unwritable even when the tests run as root.
    const std::string blocker = path("blocker");
    std::ofstream(blocker) << "x";
    const std::string exr = blocker + "/out.exr";
    const std::string png = blocker + "/out.png";
    const std::vector<io::ExrChannel> channels = {{"R", std::vector<float>(4, 0.5f)}};
    expect_io_error_naming([&] { io::write_exr(exr, 2, 2, channels); }, exr);
    const std::vector<float> rgba(16, 0.5f);
    expect_io_error_naming([&] { io::write_png_preview(png, 2, 2, rgba, 1.0); }, png);
}

// The final rename fails (a folder holds the name): the message gives the rename's reason, not
// the "Success" of the cleanup that ran after it, and no .partial file is left.
TEST_F(ImageFilesTest, FailedRenameReportsItsOwnError) {
    const std::string exr = path("color.exr");
    const std::string png = path("color.png");
    for (const std::string& name : {exr, png}) {
        fs::create_directories(name);
        std::ofstream(name + "/keep.txt") << "x";  // non-empty, so rename cannot replace it
    }
    const std::vector<io::ExrChannel> channels = {{"R", std::vector<float>(4, 0.5f)}};
    const std::vector<float> rgba(16, 0.5f);
    const std::string reason = std::error_code(EISDIR, std::generic_category()).message();
    expect_io_error_naming([&] { io::write_exr(exr, 2, 2, channels); }, reason);
    expect_io_error_naming([&] { io::write_png_preview(png, 2, 2, rgba, 1.0); }, reason);
    EXPECT_FALSE(fs::exists(exr + ".partial"));
    EXPECT_FALSE(fs::exists(png + ".partial"));
}

TEST_F(ImageFilesTest, MismatchedSizesThrow) {
    const std::string exr = path("bad.exr");
    const std::string png = path("bad.png");
    const std::vector<io::ExrChannel> good = {{"R", std::vector<float>(6)}, {"G", std::vector<float>(6)}};
    const std::vector<io::ExrChannel> short_channel = {{"R", std::vector<float>(6)}, {"G", std::vector<float>(5)}};
    const std::vector<io::ExrChannel> duplicate = {{"R", std::vector<float>(6)}, {"R", std::vector<float>(6)}};
    const std::vector<io::ExrChannel> unnamed = {{"", std::vector<float>(6)}};

    expect_io_error_naming([&] { io::write_exr(exr, 3, 2, short_channel); }, exr);
    expect_io_error_naming([&] { io::write_exr(exr, 3, 2, duplicate); }, exr);
    expect_io_error_naming([&] { io::write_exr(exr, 3, 2, unnamed); }, exr);
    expect_io_error_naming([&] { io::write_exr(exr, 0, 2, good); }, exr);
    expect_io_error_naming([&] { io::write_exr(exr, 3, -2, good); }, exr);
    expect_io_error_naming([&] { io::write_exr(exr, 2, 2, good); }, exr);
    EXPECT_FALSE(fs::exists(exr));

    const std::vector<float> rgba(3 * 2 * 4, 0.25f);
    expect_io_error_naming([&] { io::write_png_preview(png, 3, 3, rgba, 1.0); }, png);
    expect_io_error_naming([&] { io::write_png_preview(png, 0, 2, rgba, 1.0); }, png);
    const std::vector<float> rgb_only(3 * 2 * 3, 0.25f);
    expect_io_error_naming([&] { io::write_png_preview(png, 3, 2, rgb_only, 1.0); }, png);
    expect_io_error_naming([&] { io::write_png_preview(png, 3, 2, rgba, std::nan("")); }, png);
    EXPECT_FALSE(fs::exists(png));
}

TEST(SrgbEncode, EndpointsKneeAndMidValue) {
    EXPECT_EQ(io::srgb_encode(0.0), 0.0);
    EXPECT_NEAR(io::srgb_encode(1.0), 1.0, 1e-12);

    // The two pieces meet at the knee: the published constants leave a gap of about 3e-8.
    const double knee = 0.0031308;
    EXPECT_DOUBLE_EQ(io::srgb_encode(knee), 12.92 * knee);
    const double below = io::srgb_encode(std::nextafter(knee, 0.0));
    const double above = io::srgb_encode(std::nextafter(knee, 1.0));
    EXPECT_NEAR(below, 12.92 * knee, 1e-12);
    EXPECT_NEAR(above, 1.055 * std::pow(knee, 1.0 / 2.4) - 0.055, 1e-12);
    EXPECT_NEAR(above, below, 1e-7);

    // Linear segment and power segment against the formula.
    EXPECT_DOUBLE_EQ(io::srgb_encode(0.001), 12.92 * 0.001);
    EXPECT_DOUBLE_EQ(io::srgb_encode(0.5), 1.055 * std::pow(0.5, 1.0 / 2.4) - 0.055);
    EXPECT_NEAR(io::srgb_encode(0.5), 0.735356983, 1e-8);  // widely tabulated value
    EXPECT_DOUBLE_EQ(io::srgb_encode(0.18), srgb_formula(0.18));

    // Monotone over [0,1] and clamped outside.
    double previous = -1.0;
    for (int i = 0; i <= 1000; ++i) {
        const double value = io::srgb_encode(i / 1000.0);
        EXPECT_GE(value, previous);
        previous = value;
    }
    EXPECT_EQ(io::srgb_encode(-1.0), 0.0);
    EXPECT_NEAR(io::srgb_encode(5.0), 1.0, 1e-12);
}

TEST_F(ImageFilesTest, PngHasSignatureAndSize) {
    const int width = 13, height = 6;
    std::vector<float> rgba(static_cast<std::size_t>(width) * height * 4);
    for (std::size_t i = 0; i < rgba.size(); ++i) rgba[i] = static_cast<float>(i % 17) / 8.0f - 0.5f;
    // Non-finite inputs must still produce a file (as magenta), not an error.
    rgba[0] = std::numeric_limits<float>::quiet_NaN();
    rgba[5] = std::numeric_limits<float>::infinity();

    const std::string file = path("color.png");
    io::write_png_preview(file, width, height, rgba, 1.5);
    EXPECT_FALSE(fs::exists(file + ".partial"));

    const std::vector<char> bytes = file_chars(file);
    ASSERT_GE(bytes.size(), 33u);  // signature + IHDR chunk
    const std::array<std::uint8_t, 8> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    for (std::size_t i = 0; i < signature.size(); ++i) EXPECT_EQ(static_cast<std::uint8_t>(bytes[i]), signature[i]) << i;
    EXPECT_EQ(big_endian_u32(bytes, 8), 13u);  // IHDR data length
    EXPECT_EQ(std::string(bytes.data() + 12, 4), "IHDR");
    EXPECT_EQ(big_endian_u32(bytes, 16), static_cast<std::uint32_t>(width));
    EXPECT_EQ(big_endian_u32(bytes, 20), static_cast<std::uint32_t>(height));
    EXPECT_EQ(static_cast<std::uint8_t>(bytes[24]), 8);  // bit depth
    EXPECT_EQ(static_cast<std::uint8_t>(bytes[25]), 2);  // colour type: RGB, opaque
}

TEST_F(ImageFilesTest, PngOverwritesExistingFile) {
    const std::string file = path("color.png");
    std::ofstream(file) << "stale";
    const std::vector<float> rgba(2 * 1 * 4, 1.0f);
    io::write_png_preview(file, 2, 1, rgba, 1.0);
    const std::vector<char> bytes = file_chars(file);
    ASSERT_GE(bytes.size(), 8u);
    EXPECT_EQ(std::string(bytes.data() + 1, 3), "PNG");
}

TEST_F(ImageFilesTest, PngPixelsAreToneMappedAndNonFiniteIsMagenta) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    // Top row: 0.25*2 = 0.5 linear, above-one clamps, negative clamps, alpha ignored.
    // Bottom row: NaN, +Inf and -Inf each turn the whole pixel magenta.
    const std::vector<float> rgba = {
        0.25f, 0.0f, 1.0f, 0.0f, 4.0f, -3.0f, 0.001f, 0.5f, 0.0f, 0.0f, 0.0f, 1.0f,
        nan,   0.0f, 0.0f, 1.0f, 0.2f, inf,   0.2f,   1.0f, 0.2f, 0.2f, -inf, 1.0f,
    };
    const std::string file = path("pixels.png");
    io::write_png_preview(file, 3, 2, rgba, 2.0);

    const std::vector<char> bytes = file_chars(file);
    int width = 0, height = 0, components = 0;
    stbi_uc* decoded = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()), static_cast<int>(bytes.size()),
                                             &width, &height, &components, 0);
    ASSERT_NE(decoded, nullptr);
    const std::vector<int> pixels(decoded, decoded + static_cast<std::size_t>(width) * height * components);
    stbi_image_free(decoded);
    ASSERT_EQ(width, 3);
    ASSERT_EQ(height, 2);
    ASSERT_EQ(components, 3);

    const auto byte = [](double linear) { return static_cast<int>(std::lround(srgb_formula(linear) * 255.0)); };
    const std::vector<int> expected = {
        byte(0.5), 0, 255, 255, 0, byte(0.002), 0, 0, 0, 255, 0, 255, 255, 0, 255, 255, 0, 255,
    };
    EXPECT_EQ(pixels, expected);
    EXPECT_EQ(byte(0.5), 188);
}

}  // namespace
