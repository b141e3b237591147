// Which files a glTF document may make the loader read. A file from the internet names its
// buffers by URI; left to tinygltf, "../../../../etc/passwd" (or its percent-encoded form, or
// an absolute path) is read and used as vertex data, and every image file is opened although
// images are never decoded. So every external buffer URI is resolved and checked here, and
// tinygltf gets file-system callbacks that see only the files checked.
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <string>

#include "gltf_internal.h"
#include "gltf_loader.h"

namespace raio::gltf {

namespace fs = std::filesystem;

namespace {

constexpr const char* kAllow = "pass --allow-external-uris to allow it";

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// tinygltf 2.7 (dlib::urldecode) decodes '+' as a space and "%XY" with non-hex digits as 0;
// the lookup key must be the path it will ask for, byte for byte.
std::string tinygltf_decode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && s.size() > i + 2) {
      const int hi = std::max(0, hex_value(s[i + 1])), lo = std::max(0, hex_value(s[i + 2]));
      out += char(hi << 4 | lo);
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// tinygltf's JoinPath.
std::string tinygltf_join(const std::string& base, const std::string& rel) {
  if (base.empty()) return rel;
  return base.back() == '/' ? base + rel : base + "/" + rel;
}

// RFC 3986 percent-decoding ('+' is a plain character in a path).
std::string percent_decode(const std::string& s, const std::string& label) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out += s[i];
      continue;
    }
    const int hi = i + 2 < s.size() ? hex_value(s[i + 1]) : -1;
    const int lo = i + 2 < s.size() ? hex_value(s[i + 2]) : -1;
    if (hi < 0 || lo < 0) fail(label + " has a malformed percent-escape at character " + std::to_string(i + 1));
    const char c = char(hi << 4 | lo);
    if (c == '\0') fail(label + " decodes to a path holding a NUL byte");
    out += c;
    i += 2;
  }
  return out;
}

// RFC 3986 section 3.1: ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":".
std::string scheme_of(const std::string& uri) {
  const std::size_t colon = uri.find(':');
  if (colon == std::string::npos || colon == 0) return {};
  if (!std::isalpha(static_cast<unsigned char>(uri[0]))) return {};
  for (std::size_t i = 0; i < colon; ++i) {
    const unsigned char c = static_cast<unsigned char>(uri[i]);
    if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return {};
  }
  std::string s = uri.substr(0, colon);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// True when `inner` is `outer` or lies below it (both canonical).
bool is_within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// A relative path whose `..` climb above its start.
bool climbs_out(const fs::path& p) {
  long depth = 0;
  for (const fs::path& part : p) {
    if (part == "..") {
      if (--depth < 0) return true;
    } else if (part != "." && !part.empty()) {
      ++depth;
    }
  }
  return false;
}

bool read_granted(std::vector<unsigned char>* out, std::string* err, const std::string& key, void* user) {
  const FileGrant& grant = *static_cast<const FileGrant*>(user);
  auto it = grant.files.find(key);
  if (it == grant.files.end()) {
    if (err) *err = "not a buffer file the loader checked";
    return false;
  }
  std::ifstream in(it->second, std::ios::binary);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(it->second, ec);
  if (!in || ec) {
    if (err) *err = "cannot open for reading";
    return false;
  }
  // The size was checked against byteLength and kMaxBufferBytes when granted.
  if (size > kMaxBufferBytes) {
    if (err) *err = "larger than the buffer size limit";
    return false;
  }
  out->resize(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size));
  if (!in || std::uintmax_t(in.gcount()) != size) {
    if (err) *err = "read error";
    return false;
  }
  return true;
}

bool granted_exists(const std::string& key, void* user) {
  return static_cast<const FileGrant*>(user)->files.count(key) > 0;
}

std::string no_expansion(const std::string& path, void*) { return path; }

bool no_writes(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "the loader writes no files";
  return false;
}

}  // namespace

namespace {

// The checked file a relative (or, when allowed, absolute or file:) URI names; fails naming it.
fs::path resolve_uri(const std::string& uri, const std::string& label, const fs::path& base_dir, bool allow_external) {
  fs::path path;
  const std::string scheme = scheme_of(uri);
  if (scheme == "file") {
    if (!allow_external)
      fail(label + ": file: URIs are refused, they can name any file on the machine (" + kAllow + ")");
    // file:/p, file:///p or file://localhost/p (RFC 8089).
    std::string rest = uri.substr(5);
    if (rest.rfind("//", 0) == 0) {
      const std::size_t slash = rest.find('/', 2);
      const std::string host = rest.substr(2, slash == std::string::npos ? std::string::npos : slash - 2);
      if (!host.empty() && host != "localhost") fail(label + " names host '" + host + "'; only local files are read");
      rest = slash == std::string::npos ? std::string() : rest.substr(slash);
    }
    path = percent_decode(rest, label);
    if (!path.is_absolute()) fail(label + " is not an absolute file: URI");
  } else if (!scheme.empty()) {
    fail(label + ": URI scheme '" + scheme + ":' is not supported (only relative paths and data: URIs)");
  } else {
    path = percent_decode(uri, label);
    if (path.is_absolute()) {
      if (!allow_external) fail(label + " is an absolute path, outside the asset's folder (" + kAllow + ")");
    } else if (climbs_out(path) && !allow_external) {
      fail(label + " points outside the asset's folder (" + kAllow + ")");
    }
  }
  const fs::path base = base_dir.empty() ? fs::path(".") : base_dir;
  const fs::path resolved = path.is_absolute() ? path : base / path;
  std::error_code ec;
  const fs::file_status st = fs::status(resolved, ec);
  if (!fs::exists(st)) fail(label + ": file not found (looked for " + resolved.string() + ")");
  if (fs::is_directory(st)) fail(label + " names a folder, not a file");
  if (!fs::is_regular_file(st)) fail(label + " is not a regular file");
  if (!allow_external) {
    // The lexical checks above cannot see symbolic links: compare where both really are.
    const fs::path real_base = fs::canonical(base, ec);
    const fs::path real = ec ? fs::path() : fs::canonical(resolved, ec);
    if (ec || !is_within(real, real_base))
      fail(label + " leads outside the asset's folder through a symbolic link (" + kAllow + ")");
  }
  return resolved;
}

}  // namespace

fs::path resolve_buffer_uri(const BufferRef& b, const fs::path& base_dir, bool allow_external) {
  const std::string label = "buffer " + std::to_string(b.index) + " uri '" + b.uri + "'";
  if (b.uri.empty()) fail("buffer " + std::to_string(b.index) + " has an empty uri");
  const fs::path resolved = resolve_uri(b.uri, label, base_dir, allow_external);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(resolved, ec);
  if (ec) fail(label + ": cannot read its size: " + ec.message());
  if (size > kMaxBufferBytes)
    fail(label + " is " + std::to_string(size) + " bytes, more than the limit of " +
         std::to_string(kMaxBufferBytes) + " (see README \"Limits\")");
  if (size != b.byte_length)
    fail(label + " is " + std::to_string(size) + " bytes, but buffer " + std::to_string(b.index) +
         " has byteLength " + std::to_string(b.byte_length));
  return resolved;
}

void grant_buffers(const JsonFacts& facts, const fs::path& base_dir, const std::string& tinygltf_base,
                   bool glb, bool allow_external, FileGrant& grant) {
  for (const BufferRef& b : facts.buffers) {
    if (b.data_uri) continue;
    if (!b.has_uri) {
      // glTF 2.0 section 4.4.3.3: only a GLB's first buffer refers to the BIN chunk.
      if (glb && b.index == 0) continue;
      fail("buffer " + std::to_string(b.index) + " has no uri" +
           (glb ? " (only buffer 0 of a GLB may use the BIN chunk)" : ""));
    }
    const fs::path file = resolve_buffer_uri(b, base_dir, allow_external);
    auto [it, fresh] = grant.files.try_emplace(tinygltf_join(tinygltf_base, tinygltf_decode(b.uri)), file);
    // tinygltf reads '+' as a space: "a+b.bin" and "a b.bin" would both load "a b.bin".
    if (!fresh && it->second != file)
      fail("buffer " + std::to_string(b.index) + " uri '" + b.uri + "' collides with another buffer's uri ('+' and "
           "' ' are the same to the glTF parser)");
  }
}

void grant_images(const JsonFacts& facts, const fs::path& base_dir, const std::string& tinygltf_base,
                  bool allow_external, FileGrant& grant) {
  for (const ImageRef& im : facts.images) {
    const std::string label = "image " + std::to_string(im.index) + " uri '" + im.uri + "'";
    try {
      if (im.uri.empty()) fail("image " + std::to_string(im.index) + " has an empty uri");
      const fs::path file = resolve_uri(im.uri, label, base_dir, allow_external);
      std::error_code ec;
      const std::uintmax_t size = fs::file_size(file, ec);
      if (ec) fail(label + ": cannot read its size: " + ec.message());
      if (size > kMaxImageFileBytes)
        fail(label + " is " + std::to_string(size) + " bytes, more than the limit of " +
             std::to_string(kMaxImageFileBytes) + " (see README \"Limits\")");
      const std::string key = tinygltf_join(tinygltf_base, tinygltf_decode(im.uri));
      auto [it, fresh] = grant.files.try_emplace(key, file);
      if (!fresh && it->second != file) fail(label + " collides with another file's uri");
    } catch (const Problem& p) {
      grant.refused_images[im.index] = p.what();
    }
  }
}

tinygltf::FsCallbacks granted_fs(FileGrant& grant) {
  tinygltf::FsCallbacks fs{};
  fs.FileExists = granted_exists;
  fs.ExpandFilePath = no_expansion;
  fs.ReadWholeFile = read_granted;
  fs.WriteWholeFile = no_writes;
  fs.user_data = &grant;
  return fs;
}

}  // namespace raio::gltf
