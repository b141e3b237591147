// Preloaded into every process of a sanitizer test run (tools/dev.sh sanitize). LeakSanitizer
// symbolizes leaks at exit, after the Vulkan loader has dlclose()d the validation layer and
// the driver, so their leaks show as "<unknown module>" and no suppression can name them.
// Keeping every library mapped lets a leak be attributed to its library: tools/lsan.supp
// then suppresses the validation layer's own leaks by name and reports everything else.
extern "C" int dlclose(void*) { return 0; }
