#include "io/image_files.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>

// Debian's libstb ships the compiled implementation (libstb.so), so only the declarations here.
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

namespace io {
namespace {

std::string quoted(const std::string& path) { return "'" + path + "'"; }

// Outputs are written beside the target and renamed into place: a crash or a full disk must not
// leave a truncated file under the real name looking complete.
std::string temp_path_for(const std::string& path) { return path + ".partial"; }

void discard_temp(const std::string& temp) {
    std::error_code ec;  // best effort: the original error is the one worth reporting
    std::filesystem::remove(temp, ec);
}

void commit_temp(const std::string& temp, const std::string& path) {
    std::error_code ec;
    std::filesystem::rename(temp, path, ec);
    if (ec) {
        discard_temp(temp);  // with its own error_code: reusing ec here reported "Success"
        throw IoError("cannot move " + quoted(temp) + " to " + quoted(path) + ": " + ec.message());
    }
}

std::size_t pixel_count(const char* what, const std::string& path, int width, int height) {
    if (width <= 0 || height <= 0) {
        throw IoError(std::string(what) + " " + quoted(path) + ": size " + std::to_string(width) + "x" +
                      std::to_string(height) + " must be positive");
    }
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
}

void validate_channels(const std::string& path, std::size_t pixels, const std::vector<ExrChannel>& channels) {
    if (channels.empty()) throw IoError("write_exr " + quoted(path) + ": no channels");
    std::set<std::string_view> seen;
    for (const ExrChannel& channel : channels) {
        if (channel.name.empty()) throw IoError("write_exr " + quoted(path) + ": empty channel name");
        if (!seen.insert(channel.name).second) {
            throw IoError("write_exr " + quoted(path) + ": duplicate channel '" + channel.name + "'");
        }
        if (channel.values.size() != pixels) {
            throw IoError("write_exr " + quoted(path) + ": channel '" + channel.name + "' has " +
                          std::to_string(channel.values.size()) + " values, expected " + std::to_string(pixels));
        }
    }
}

std::uint8_t to_byte(double encoded) { return static_cast<std::uint8_t>(std::lround(encoded * 255.0)); }

}  // namespace

void write_exr(const std::string& path, int width, int height, const std::vector<ExrChannel>& channels) {
    const std::size_t pixels = pixel_count("write_exr", path, width, height);
    validate_channels(path, pixels, channels);

    const std::string temp = temp_path_for(path);
    try {
        Imf::Header header(width, height);
        header.compression() = Imf::ZIP_COMPRESSION;
        Imf::FrameBuffer frame_buffer;
        const std::size_t row_bytes = sizeof(float) * static_cast<std::size_t>(width);
        for (const ExrChannel& channel : channels) {
            header.channels().insert(channel.name, Imf::Channel(Imf::FLOAT));
            frame_buffer.insert(channel.name, Imf::Slice::Make(Imf::FLOAT, channel.values.data(), header.dataWindow(),
                                                               sizeof(float), row_bytes));
        }
        {
            // The offset table is written by the destructor, which swallows errors; hence the check below.
            Imf::OutputFile file(temp.c_str(), header);
            file.setFrameBuffer(frame_buffer);
            file.writePixels(height);
        }
        if (!Imf::InputFile(temp.c_str()).isComplete()) throw IoError("file is incomplete after writing");
    } catch (const std::exception& e) {
        discard_temp(temp);
        throw IoError("cannot write EXR " + quoted(path) + ": " + e.what());
    }
    commit_temp(temp, path);
}

const ExrChannel* ExrImage::find(std::string_view name) const {
    for (const ExrChannel& channel : channels) {
        if (channel.name == name) return &channel;
    }
    return nullptr;
}

ExrImage read_exr(const std::string& path) {
    try {
        Imf::InputFile file(path.c_str());
        const Imf::Header& header = file.header();
        const Imath::Box2i window = header.dataWindow();
        const std::int64_t width = std::int64_t{window.max.x} - window.min.x + 1;
        const std::int64_t height = std::int64_t{window.max.y} - window.min.y + 1;
        if (width <= 0 || height <= 0 || width > INT_MAX || height > INT_MAX) {
            throw IoError("invalid data window");
        }
        if (!file.isComplete()) throw IoError("file is incomplete");

        ExrImage image;
        image.width = static_cast<int>(width);
        image.height = static_cast<int>(height);
        const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
        const std::size_t row_bytes = sizeof(float) * static_cast<std::size_t>(width);

        for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
            if (it.channel().xSampling != 1 || it.channel().ySampling != 1) {
                throw IoError(std::string("subsampled channel '") + it.name() + "' is not supported");
            }
            image.channels.push_back(ExrChannel{it.name(), std::vector<float>(pixels)});
        }
        // Slices are made only once `channels` has stopped growing, so their pointers stay valid.
        // FLOAT in the frame buffer makes OpenEXR convert HALF and UINT channels for us.
        Imf::FrameBuffer frame_buffer;
        for (ExrChannel& channel : image.channels) {
            frame_buffer.insert(channel.name,
                                Imf::Slice::Make(Imf::FLOAT, channel.values.data(), window, sizeof(float), row_bytes));
        }
        file.setFrameBuffer(frame_buffer);
        file.readPixels(window.min.y, window.max.y);
        return image;
    } catch (const std::exception& e) {
        throw IoError("cannot read EXR " + quoted(path) + ": " + e.what());
    }
}

double srgb_encode(double linear) {
    if (std::isnan(linear)) return linear;
    const double x = std::clamp(linear, 0.0, 1.0);
    // IEC 61966-2-1 OETF; the two pieces meet at the knee to within 3e-8.
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

double auto_exposure_from_log_mean(double mean_log_luminance, std::size_t count) {
    if (count == 0 || !std::isfinite(mean_log_luminance)) return 1.0;
    return std::clamp(0.18 / std::exp(mean_log_luminance), 1e-6, 1e6);
}

double auto_exposure(std::span<const float> rgba) {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i + 3 < rgba.size(); i += 4) {
        if (rgba[i + 3] == 0.0f) continue;
        const double luminance = 0.2126 * rgba[i] + 0.7152 * rgba[i + 1] + 0.0722 * rgba[i + 2];
        if (!std::isfinite(luminance)) continue;
        sum += std::log(std::max(luminance, 1e-6));
        ++count;
    }
    return auto_exposure_from_log_mean(count ? sum / double(count) : 0.0, count);
}

void write_png_rgb8(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb) {
    const std::size_t pixels = pixel_count("write_png_rgb8", path, width, height);
    if (rgb.size() != pixels * 3)
        throw IoError("write_png_rgb8 " + quoted(path) + ": " + std::to_string(rgb.size()) + " bytes, expected " +
                      std::to_string(pixels * 3) + " (RGB)");
    // Encode to memory so file errors are ours to detect and report, not stb's silent fwrite.
    std::vector<char> encoded;
    auto append = [](void* context, void* data, int size) {
        auto* bytes = static_cast<std::vector<char>*>(context);
        bytes->insert(bytes->end(), static_cast<char*>(data), static_cast<char*>(data) + size);
    };
    if (stbi_write_png_to_func(append, &encoded, width, height, 3, const_cast<std::uint8_t*>(rgb.data()), width * 3) == 0 ||
        encoded.empty()) {
        throw IoError("cannot encode PNG " + quoted(path));
    }

    const std::string temp = temp_path_for(path);
    {
        errno = 0;
        std::ofstream file(temp, std::ios::binary | std::ios::trunc);
        if (file) file.write(encoded.data(), static_cast<std::streamsize>(encoded.size()));
        if (file) file.close();
        if (!file) {
            const int error = errno;  // streams do not report why; errno from open/write usually does
            discard_temp(temp);
            throw IoError("cannot write PNG " + quoted(path) +
                          (error != 0 ? ": " + std::string(std::strerror(error)) : ""));
        }
    }
    commit_temp(temp, path);
}

void write_png_preview(const std::string& path, int width, int height, std::span<const float> rgba, double exposure) {
    const std::size_t pixels = pixel_count("write_png_preview", path, width, height);
    if (rgba.size() != pixels * 4) {
        throw IoError("write_png_preview " + quoted(path) + ": " + std::to_string(rgba.size()) + " floats, expected " +
                      std::to_string(pixels * 4) + " (RGBA)");
    }
    if (!std::isfinite(exposure) || exposure <= 0.0) {
        throw IoError("write_png_preview " + quoted(path) + ": exposure must be finite and positive");
    }
    // stb takes int sizes and strides.
    if (pixels * 3 > static_cast<std::size_t>(INT_MAX)) {
        throw IoError("write_png_preview " + quoted(path) + ": image too large for PNG writer");
    }

    std::vector<std::uint8_t> rgb(pixels * 3);
    for (std::size_t i = 0; i < pixels; ++i) {
        const float* in = &rgba[i * 4];
        std::uint8_t* out = &rgb[i * 3];
        if (!std::isfinite(in[0]) || !std::isfinite(in[1]) || !std::isfinite(in[2])) {
            out[0] = 255, out[1] = 0, out[2] = 255;  // a NaN must show, not clamp to black
            continue;
        }
        for (int c = 0; c < 3; ++c) out[c] = to_byte(srgb_encode(static_cast<double>(in[c]) * exposure));
    }

    write_png_rgb8(path, width, height, rgb);
}

}  // namespace io
