// The validation messenger: counts every warning and error the Khronos layer reports
// (synchronization validation included), process-wide, so tests and --validation can fail on
// any message. Library code never prints; the last messages are kept for whoever reports.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace raio::vk {

std::size_t validation_message_count();
// The most recent messages (at most 32), oldest first.
std::vector<std::string> recent_validation_messages();

// Messenger create info with the counting callback, for vkCreateInstance's pNext (covers
// instance creation) and vkCreateDebugUtilsMessengerEXT.
VkDebugUtilsMessengerCreateInfoEXT messenger_create_info();

}  // namespace raio::vk
