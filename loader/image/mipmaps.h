// Mipmaps on the CPU (docs/performance.md): the renderer uploads every level itself instead
// of glGenerateMipmap, which on llvmpipe compiles a blit shader in every process. No GL.
#pragma once

#include <vector>

#include "scene.h"

namespace gp {

// How a level's texels are averaged.
//  SrgbColor: colour channels (the first three, or the first one of a grey image) decoded
//             from sRGB to linear light, averaged, encoded back (rounded to nearest); a
//             fourth (or second) channel is alpha, averaged as it is.
//  NormalMap: texels decoded as vectors (2 c - 1) in the first three channels, averaged,
//             renormalised to unit length (a zero average becomes +Z), encoded back; a
//             fourth channel averaged as it is. Images of fewer than three channels: Linear.
//  Linear:    every channel averaged as it is.
// Float images are averaged as they are, whatever the filter.
enum class MipFilter { SrgbColor,
                       NormalMap,
                       Linear };

// The next level of `src`: each side halved (rounded down, at least 1) by a box filter
// over the source texels each destination texel covers: 2 x 2 texels for even sides, and
// for an odd side n three texels with weights ((m - i), m, (i + 1)) / n, m = n / 2 (the
// exact box of a destination texel over the source). 8-bit results are rounded to nearest.
// Each level is made from the previous, quantised one, so halving an image k times gives
// level k of its chain exactly.
// The result keeps the source's srgb and first_channel.
Image halveImage(const Image& src, MipFilter filter);

namespace detail {
// halveImage with the loop for even sides (the one halveImage takes for them) on or off: the
// two give the same bytes (tests/unit/mipmaps_test.cpp checks it).
Image halveImage(const Image& src, MipFilter filter, bool even_fast_path);
}  // namespace detail

// Levels 1 .. down to 1 x 1 below `level0` (empty for a 1 x 1 image).
std::vector<Image> mipChain(const Image& level0, MipFilter filter);

// What the renderer uploads of an image: its level 0 and, with `chain`, the levels below it,
// in the layout a texture upload copies as it is. An 8-bit three-channel image is widened to
// four channels, alpha 255: llvmpipe converts three-channel texels one by one at upload (about
// 5x the time of a four-channel copy, docs/performance.md) and the texture reads the same
// colours and alpha 1 either way. The chain is made from the widened level, which gives the
// same colours as mipChain of the source (alpha, averaged as it is, stays 255). The widened
// level's buffer is reserved for the whole texture (every level, each rounded up to 64
// bytes), touched only as far as level 0: freed after the upload, it can hold the driver's
// storage for the next texture of its size on pages already faulted in.
// The channels uploadLevels gives an image of `channels` channels: 4 for 8-bit RGB, else its own.
inline int uploadChannels(int channels, bool is_float) { return !is_float && channels == 3 ? 4 : channels; }
struct UploadLevels {
  Image widened;  // level 0 when it differs from the source's (else empty)
  std::vector<Image> below;  // levels 1 .. (empty without a chain)
  const Image& level0(const Image& source) const { return widened.width > 0 ? widened : source; }
};
// `alpha` (optional; std::invalid_argument where it does not fit, texels missing among them):
// an 8-bit image of level0's size whose channel `channel` (of its own
// channels) becomes the alpha of level 0, texel for texel, in place of level0's own (the
// plan's packing of a scalar map into an RGB map's free channel, viewer/plan/plan.h). Level 0
// is then four channels whatever level0's three or four; the chain averages that alpha as it
// averages any alpha (plain data), which gives the bytes the channel's own chain would have.
struct AlphaChannel {
  const Image* image = nullptr;
  int channel = 0;
};
UploadLevels uploadLevels(const Image& level0, MipFilter filter, bool chain, const AlphaChannel& alpha = {});
// Whether `alpha` fits `level0` as uploadLevels requires: both 8-bit with all their texels,
// of one size, level0 of three or four channels, the channel one of the image's.
bool alphaChannelFits(const Image& level0, const AlphaChannel& alpha);

}  // namespace gp
