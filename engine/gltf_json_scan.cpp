// One streaming pass over a glTF document's JSON before tinygltf sees it. nlohmann's SAX
// parser keeps its own stack on the heap, so nesting is counted here and refused before
// tinygltf's recursive value parser could overflow the real stack on it. The same pass
// picks up what tinygltf reads too leniently (an optional unsigned field that is negative,
// fractional or not a number becomes 0) and what the loader must decide before tinygltf
// opens any file (the buffers' URIs and lengths, the glTF version).
#include <charconv>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gltf_internal.h"
#include "gltf_loader.h"

namespace raio::gltf {

namespace {

using json = nlohmann::json;

std::string json_one_line(std::string what) {
  // "[json.exception.parse_error.101] parse error at line 1, column 2: ..." -> keep the rest.
  if (auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
  for (char& c : what)
    if (c == '\n' || c == '\r') c = ' ';
  return what;
}

// Fields that must be JSON unsigned integers, by top-level array (glTF 2.0 schema).
enum class Field { none, offset, length, stride, count, uri, image_uri, other };

Field field_of(const std::string& section, const std::string& key) {
  if (section == "accessors") {
    if (key == "byteOffset") return Field::offset;
    if (key == "count") return Field::count;
  } else if (section == "bufferViews") {
    if (key == "byteOffset") return Field::offset;
    if (key == "byteLength") return Field::length;
    if (key == "byteStride") return Field::stride;
  } else if (section == "buffers") {
    if (key == "byteLength") return Field::length;
    if (key == "uri") return Field::uri;
  } else if (section == "images") {
    if (key == "uri") return Field::image_uri;
  }
  return Field::none;
}

const char* singular(const std::string& section) {
  if (section == "accessors") return "accessor";
  if (section == "bufferViews") return "bufferView";
  if (section == "images") return "image";
  return "buffer";
}

struct Version {
  int major = -1, minor = -1;
};
// "<major>.<minor>" (glTF 2.0 section 5.2, asset.version); {-1, -1} when malformed.
Version parse_version(const std::string& s) {
  Version v;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v.major);
  if (ec != std::errc() || p == end || *p != '.') return {};
  auto [q, ec2] = std::from_chars(p + 1, end, v.minor);
  if (ec2 != std::errc() || q != end) return {};
  return v;
}

class Scanner {
 public:
  explicit Scanner(JsonFacts& facts) : facts_(facts) {}

  // --- nlohmann::json_sax interface ---
  bool null() { return scalar("null"); }
  bool boolean(bool b) { return scalar(b ? "true" : "false"); }
  bool number_integer(json::number_integer_t v) { return scalar(std::to_string(v)); }
  bool number_unsigned(json::number_unsigned_t v) {
    const Where w = begin_value();
    if (w.field == Field::none) return true;
    if (w.field == Field::uri || w.field == Field::image_uri) fail(w.label() + " uri must be a string");
    if (w.field == Field::count && v > kMaxAccessorElements)
      fail(w.label() + " count " + std::to_string(v) + " is out of range (at most " +
           std::to_string(kMaxAccessorElements) + " elements, see README \"Limits\")");
    if (w.section == "buffers" && w.field == Field::length) {
      if (v == 0) fail(w.label() + " has byteLength 0; glTF requires at least 1");
      buffer(w.index).byte_length = v;
    }
    return true;
  }
  bool number_float(json::number_float_t, const json::string_t& text) { return scalar(text); }
  bool string(json::string_t& s) {
    const Where w = begin_value();
    if (frames_.size() == 2 && !frames_[1].object &&
        (frames_[0].key == "extensionsRequired" || frames_[0].key == "extensionsUsed")) {
      (frames_[0].key == "extensionsRequired" ? facts_.extensions_required : facts_.extensions_used).push_back(s);
      return true;
    }
    if (w.field == Field::image_uri) {
      if (s.rfind("data:", 0) != 0) facts_.images.push_back({int(w.index), s});
      return true;
    }
    if (w.in_asset && (w.key == "version" || w.key == "minVersion")) {
      (w.key == "version" ? version_ : min_version_) = s;
      (w.key == "version" ? has_version_ : has_min_version_) = true;
      return true;
    }
    if (w.field == Field::uri) {
      BufferRef& b = buffer(w.index);
      b.has_uri = true;
      b.data_uri = s.rfind("data:", 0) == 0;
      if (!b.data_uri) b.uri = s;
      return true;
    }
    if (w.field != Field::none) not_unsigned(w, "\"" + s.substr(0, 32) + "\"");
    return true;
  }
  bool binary(json::binary_t&) { return scalar("binary"); }
  bool start_object(std::size_t) { return open(true); }
  bool key(json::string_t& k) {
    frames_.back().key = k;
    return true;
  }
  bool end_object() { return close(); }
  bool start_array(std::size_t) { return open(false); }
  bool end_array() { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    fail("malformed JSON: " + json_one_line(e.what()));
  }

  void finish() {
    if (!has_version_) fail("asset.version is missing; a glTF 2.0 file must have asset.version");
    const Version v = parse_version(version_);
    if (v.major != 2)
      fail("asset.version '" + version_ + "' is not supported: only glTF 2.x loads (asset.version \"2.0\")");
    if (has_min_version_) {
      const Version m = parse_version(min_version_);
      if (m.major != 2 || m.minor != 0)
        fail("asset.minVersion '" + min_version_ + "' is not supported: this loader reads glTF 2.0");
    }
    if (nodes_ > kMaxNodes)
      fail(std::to_string(nodes_) + " nodes: more than the limit of " + std::to_string(kMaxNodes) +
           " (see README \"Limits\")");
  }

 private:
  struct Frame {
    bool object = false;
    std::string key;        // the member being read, in an object
    std::size_t index = 0;  // the next element's index, in an array
  };
  // Where a value sits, as far as the checks care: element `index` of top-level array
  // `section`, member `key` of it; or a member of the top-level "asset" object.
  struct Where {
    std::string section;
    std::size_t index = 0;
    std::string key;
    Field field = Field::none;
    bool in_asset = false;
    std::string label() const { return std::string(singular(section)) + " " + std::to_string(index); }
  };

  Where begin_value() {
    Where w;
    if (frames_.empty()) {
      fail("malformed JSON: the top level is not an object");
    }
    Frame& top = frames_.back();
    if (!top.object) ++top.index;
    if (frames_.size() == 2 && frames_[1].object && frames_[0].key == "asset") {
      w.in_asset = true;
      w.key = frames_[1].key;
    }
    if (frames_.size() == 2 && !frames_[1].object && frames_[0].key == "nodes") ++nodes_;
    if (frames_.size() == 3 && !frames_[1].object && frames_[2].object) {
      w.section = frames_[0].key;
      w.index = frames_[1].index - 1;
      w.key = frames_[2].key;
      w.field = field_of(w.section, w.key);
    }
    return w;
  }

  [[noreturn]] void not_unsigned(const Where& w, const std::string& got) {
    fail(w.label() + " " + w.key + " must be a non-negative integer (got " + got + ")");
  }

  bool scalar(const std::string& text) {
    const Where w = begin_value();
    if (w.field == Field::uri || w.field == Field::image_uri) fail(w.label() + " uri must be a string");
    if (w.field != Field::none) not_unsigned(w, text);
    return true;
  }

  bool open(bool object) {
    if (!frames_.empty()) {
      const Where w = begin_value();
      if (w.field == Field::image_uri) fail(w.label() + " uri must be a string");
      if (w.field != Field::none) not_unsigned(w, object ? "an object" : "an array");
      // Every buffer counts, also one without the fields looked at above.
      if (object && frames_.size() == 2 && !frames_[1].object && frames_[0].key == "buffers")
        buffer(frames_[1].index - 1);
    } else if (!object) {
      fail("malformed JSON: the top level is not an object");
    }
    if (frames_.size() >= kMaxJsonDepth)
      fail("JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
           " levels (the limit, see README \"Limits\")");
    frames_.push_back({object, {}, 0});
    return true;
  }

  bool close() {
    frames_.pop_back();
    return true;
  }

  BufferRef& buffer(std::size_t index) {
    while (facts_.buffers.size() <= index) {
      BufferRef b;
      b.index = int(facts_.buffers.size());
      facts_.buffers.push_back(b);
    }
    return facts_.buffers[index];
  }

  JsonFacts& facts_;
  std::vector<Frame> frames_;
  std::size_t nodes_ = 0;
  std::string version_, min_version_;
  bool has_version_ = false, has_min_version_ = false;
};

}  // namespace

JsonFacts scan_json(std::string_view text) {
  JsonFacts facts;
  Scanner scanner(facts);
  // A scalar at the top level reaches no callback that could refuse it before the end.
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && text[first] != '{' && text[first] != '[')
    fail("malformed JSON: the top level is not an object");
  json::sax_parse(text.begin(), text.end(), &scanner);
  scanner.finish();
  return facts;
}

}  // namespace raio::gltf
