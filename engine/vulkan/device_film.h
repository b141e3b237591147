// A frame region's film (vec4 radiance sums) and AOVs in device memory, and the only copies
// of it that cross to the host: whole tiles, once they are finished (resolve), or a tile's
// sums so far when it moves here from another device (upload). Same layout as HostFilm
// (row-major over the region), so a tile is a run of rows in both.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "buffer.h"
#include "engine/pixel_rect.h"
#include "texel_view.h"

namespace raio::vk {

class CommandSlot;

class DeviceFilm {
 public:
  // Buffers for `pixels` (kept when big enough). Returns true when they were remade.
  bool ensure(const Context& ctx, std::size_t pixels, bool aov);
  // Zeros the film and AOVs and makes the writes visible to compute (recorded into cmd).
  void clear(VkCommandBuffer cmd) const;
  // Bytes copied. Film sums always, AOVs when `aov` (and the film has them).
  std::uint64_t to_host(const Context& ctx, CommandSlot& slot, std::span<const PixelRect> tiles, HostFilm& host,
                        bool aov) const;
  std::uint64_t to_device(const Context& ctx, CommandSlot& slot, std::span<const PixelRect> tiles,
                          const HostFilm& host) const;

  const Buffer& film() const { return film_; }
  const Buffer& aov() const { return aov_; }
  const TexelView& film_texels() const { return film_texels_; }

 private:
  Buffer film_, aov_;
  TexelView film_texels_;
  std::size_t pixels_ = 0;
  bool has_aov_ = false;
};

}  // namespace raio::vk
