#include "pipelines.h"

#include <vector>

#include "context.h"
#include "engine/error.h"
#include "kernel_registry.h"
#include "shared/bindings.h"
#include "shared/layout.h"
#include "spirv_exact.h"
#include "vk_check.h"

namespace raio::vk {

VkDescriptorType descriptor_type(std::uint32_t binding) {
  switch (gpu::binding_kind(binding)) {
    case gpu::RAIO_KIND_UNIFORM: return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    case gpu::RAIO_KIND_TEXELS:
    case gpu::RAIO_KIND_WORDS: return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    default: return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  }
}

Pipelines::Pipelines(const Context& ctx, const DeviceProfile& profile) : device_(ctx.device()), profile_(profile) {
  std::vector<VkDescriptorSetLayoutBinding> bindings(gpu::RAIO_BINDING_COUNT);
  for (std::uint32_t b = 0; b < gpu::RAIO_BINDING_COUNT; ++b) {
    bindings[b].binding = b;
    bindings[b].descriptorType = descriptor_type(b);
    bindings[b].descriptorCount = 1;
    bindings[b].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  VkDescriptorSetLayoutCreateInfo dl{};
  dl.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  dl.bindingCount = static_cast<std::uint32_t>(bindings.size());
  dl.pBindings = bindings.data();
  RAIO_VK_CHECK(vkCreateDescriptorSetLayout(device_, &dl, nullptr, &set_layout_));

  VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(gpu::FrameParams) + sizeof(gpu::PassParams)};
  static_assert(sizeof(gpu::FrameParams) + sizeof(gpu::PassParams) <= 128, "push constants beyond the guaranteed 128 B");
  VkPipelineLayoutCreateInfo pl{};
  pl.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  pl.setLayoutCount = 1;
  pl.pSetLayouts = &set_layout_;
  pl.pushConstantRangeCount = 1;
  pl.pPushConstantRanges = &push;
  RAIO_VK_CHECK(vkCreatePipelineLayout(device_, &pl, nullptr, &layout_));
}

Pipelines::~Pipelines() {
  for (auto& [k, p] : pipelines_) vkDestroyPipeline(device_, p, nullptr);
  for (auto& [k, m] : modules_) vkDestroyShaderModule(device_, m, nullptr);
  if (layout_) vkDestroyPipelineLayout(device_, layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
}

VkShaderModule Pipelines::module(const std::string& kernel) {
  if (auto it = modules_.find(kernel); it != modules_.end()) return it->second;
  auto embedded = kernel_spirv(kernel);
  if (embedded.empty()) throw Error("vulkan", "kernel '" + kernel + "' is not embedded in this build");
  const std::vector<std::uint32_t> spirv = without_contraction(embedded);
  VkShaderModuleCreateInfo mi{};
  mi.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  mi.codeSize = spirv.size() * sizeof(std::uint32_t);
  mi.pCode = spirv.data();
  VkShaderModule m;
  RAIO_VK_CHECK(vkCreateShaderModule(device_, &mi, nullptr, &m));
  modules_[kernel] = m;
  return m;
}

VkPipeline Pipelines::get(const SpecKey& key) {
  if (auto it = pipelines_.find(key); it != pipelines_.end()) return it->second;
  const std::uint32_t values[5] = {key.flags, key.light_count, key.has_output_queue ? 1u : 0u,
                                   profile_.texel_reads ? 1u : 0u, profile_.dispatch_ranges};
  const VkSpecializationMapEntry entries[5] = {{gpu::RAIO_SPEC_FLAGS, 0, 4},
                                               {gpu::RAIO_SPEC_LIGHT_COUNT, 4, 4},
                                               {gpu::RAIO_SPEC_HAS_OUTPUT_QUEUE, 8, 4},
                                               {gpu::RAIO_SPEC_TEXEL_READS, 12, 4},
                                               {gpu::RAIO_SPEC_DISPATCH_RANGES, 16, 4}};
  VkSpecializationInfo spec{5, entries, sizeof(values), values};
  VkComputePipelineCreateInfo ci{};
  ci.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
  ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  ci.stage.module = module(key.kernel);
  ci.stage.pName = "main";
  ci.stage.pSpecializationInfo = &spec;
  ci.layout = layout_;
  VkPipeline p;
  RAIO_VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &ci, nullptr, &p));
  pipelines_[key] = p;
  return p;
}

}  // namespace raio::vk
