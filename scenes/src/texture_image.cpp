// Issue 19: the images of a scene's texture (ffconform/texture_image.h).
#include "ffconform/texture_image.h"

#include "ffconform/image_io.h"

#include <algorithm>
#include <cmath>

namespace ffc {

namespace {

std::uint8_t unorm8(double c) { return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)); }

TextureLevelImage level0(const scene::TextureImage& im) {
    TextureLevelImage l;
    l.width = im.size[0], l.height = im.size[1];
    l.rgba.resize(static_cast<std::size_t>(l.width) * static_cast<std::size_t>(l.height) * 4);
    std::uint32_t state = static_cast<std::uint32_t>(im.seed) * 2654435761u + 1u;
    auto next = [&state] { // xorshift32
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        return state;
    };
    for (int y = 0; y < l.height; ++y)
        for (int x = 0; x < l.width; ++x) {
            std::uint8_t* t = &l.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(l.width) +
                                       static_cast<std::size_t>(x)) * 4];
            switch (im.pattern) {
            case scene::TextureImage::Pattern::Checker: {
                const int cell = x * im.cells / l.width + y * im.cells / l.height;
                const scene::Vec4& c = im.colors[static_cast<std::size_t>(cell % 2)];
                for (int k = 0; k < 4; ++k) t[k] = unorm8(c[static_cast<std::size_t>(k)]);
                break;
            }
            case scene::TextureImage::Pattern::Gradient: {
                const double fx = l.width > 1 ? double(x) / (l.width - 1) : 0.0;
                const double fy = l.height > 1 ? double(y) / (l.height - 1) : 0.0;
                const double f = (fx + fy) / 2;
                for (std::size_t k = 0; k < 4; ++k) t[k] = unorm8(im.colors[0][k] + (im.colors[1][k] - im.colors[0][k]) * f);
                break;
            }
            case scene::TextureImage::Pattern::Noise: {
                const std::uint32_t r = next();
                for (int k = 0; k < 4; ++k) t[k] = static_cast<std::uint8_t>(r >> (8 * k));
                break;
            }
            case scene::TextureImage::Pattern::File: break; // texture_levels reads it
            }
        }
    return l;
}

TextureLevelImage half(const TextureLevelImage& a) {
    TextureLevelImage l;
    l.width = std::max(1, a.width / 2), l.height = std::max(1, a.height / 2);
    l.rgba.resize(static_cast<std::size_t>(l.width) * static_cast<std::size_t>(l.height) * 4);
    auto at = [&](int x, int y, int k) {
        x = std::min(x, a.width - 1), y = std::min(y, a.height - 1);
        return static_cast<int>(a.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(a.width) +
                                        static_cast<std::size_t>(x)) * 4 + static_cast<std::size_t>(k)]);
    };
    for (int y = 0; y < l.height; ++y)
        for (int x = 0; x < l.width; ++x)
            for (int k = 0; k < 4; ++k) {
                const int sum = at(2 * x, 2 * y, k) + at(2 * x + 1, 2 * y, k) + at(2 * x, 2 * y + 1, k) +
                                at(2 * x + 1, 2 * y + 1, k);
                l.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(l.width) + static_cast<std::size_t>(x)) * 4 +
                       static_cast<std::size_t>(k)] = static_cast<std::uint8_t>((sum + 2) / 4);
            }
    return l;
}

} // namespace

Result<std::vector<TextureLevelImage>> texture_levels(const scene::Texture& texture) {
    std::vector<TextureLevelImage> levels;
    if (texture.image.pattern == scene::TextureImage::Pattern::File) {
        auto image = read_image(texture.image.file);
        if (!image) return Error{"texture.image.file: " + image.error().message};
        if (image->width > 16384 || image->height > 16384)
            return Error{"texture.image.file: \"" + texture.image.file + "\" is " + std::to_string(image->width) + "x" +
                         std::to_string(image->height) + "; expected at most 16384 texels a side (GL_MAX_TEXTURE_SIZE)"};
        levels.push_back({image->width, image->height, std::move(image->rgba8)}); // bottom-up rows: t = 0 first
    } else {
        levels.push_back(level0(texture.image));
    }
    while (texture.mipmaps && (levels.back().width > 1 || levels.back().height > 1)) levels.push_back(half(levels.back()));
    return levels;
}

} // namespace ffc
