// The one descriptor set layout and pipeline layout every kernel shares (bindings from
// kernels/shared/bindings.h), and compute pipelines built per kernel and specialization:
// the frame's flags, light count and whether shade has an output queue are constants, so a
// scene's unused features (BVH, normals, AOV, shadows, mirrors) compile away.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <tuple>

#include <vulkan/vulkan.h>

#include "device_profile.h"

namespace raio::vk {

class Context;

// The descriptor type of a set-0 binding (kernels/shared/bindings.h: binding_kind).
VkDescriptorType descriptor_type(std::uint32_t binding);

struct SpecKey {
  std::string kernel;  // kernels/<kernel>.comp
  std::uint32_t flags = 0;
  std::uint32_t light_count = 0;
  bool has_output_queue = false;
  bool operator<(const SpecKey& o) const {
    return std::tie(kernel, flags, light_count, has_output_queue) <
           std::tie(o.kernel, o.flags, o.light_count, o.has_output_queue);
  }
};

class Pipelines {
 public:
  // The profile's choices (texel or storage reads, dispatch ranges) are specialization
  // constants of every pipeline.
  Pipelines(const Context& ctx, const DeviceProfile& profile);
  ~Pipelines();
  Pipelines(const Pipelines&) = delete;
  Pipelines& operator=(const Pipelines&) = delete;

  VkDescriptorSetLayout set_layout() const { return set_layout_; }
  VkPipelineLayout layout() const { return layout_; }
  // Built on first use and kept; throws if the kernel's SPIR-V is not embedded.
  VkPipeline get(const SpecKey& key);
  std::size_t size() const { return pipelines_.size(); }

 private:
  VkShaderModule module(const std::string& kernel);
  VkDevice device_;
  DeviceProfile profile_;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  std::map<std::string, VkShaderModule> modules_;
  std::map<SpecKey, VkPipeline> pipelines_;
};

}  // namespace raio::vk
