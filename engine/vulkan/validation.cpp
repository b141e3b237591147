#include "validation.h"

#include <atomic>
#include <deque>
#include <mutex>

namespace raio::vk {
namespace {

std::atomic<std::size_t> g_count{0};
std::mutex g_mutex;
std::deque<std::string> g_recent;
constexpr std::size_t kKeep = 32;

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                          VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
  // Info and verbose messages are the loader's chatter, not findings.
  if (severity < VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) return VK_FALSE;
  g_count.fetch_add(1, std::memory_order_relaxed);
  std::lock_guard lock(g_mutex);
  g_recent.emplace_back(data && data->pMessage ? data->pMessage : "(no text)");
  if (g_recent.size() > kKeep) g_recent.pop_front();
  return VK_FALSE;  // never abort the call: the count decides
}

}  // namespace

std::size_t validation_message_count() { return g_count.load(std::memory_order_relaxed); }

std::vector<std::string> recent_validation_messages() {
  std::lock_guard lock(g_mutex);
  return {g_recent.begin(), g_recent.end()};
}

VkDebugUtilsMessengerCreateInfoEXT messenger_create_info() {
  VkDebugUtilsMessengerCreateInfoEXT ci{};
  ci.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
  ci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  ci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                   VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  ci.pfnUserCallback = on_message;
  return ci;
}

}  // namespace raio::vk
