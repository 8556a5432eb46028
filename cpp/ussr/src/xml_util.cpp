// SPDX-License-Identifier: MIT
#include "xml_util.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace ussr {

int XmlSource::line_of(ptrdiff_t offset) const {
  if (!text || offset < 0) return 0;
  size_t end = std::min(static_cast<size_t>(offset), text->size());
  return 1 + static_cast<int>(std::count(text->begin(), text->begin() + static_cast<ptrdiff_t>(end), '\n'));
}

double parse_number(const XmlSource& src, const pugi::xml_node& n, const std::string& what, const std::string& text) {
  const char* s = text.c_str();
  while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r') ++s;
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(s, &end);
  while (end && (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r')) ++end;
  if (end == s || !end || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    src.fail(n, cat(what, ": expected a number, got '", text, "'"));
  return v;
}

std::vector<double> parse_numbers(const XmlSource& src, const pugi::xml_node& n, const std::string& what,
                                  const std::string& text, size_t count) {
  std::string t = text;
  std::replace(t.begin(), t.end(), ',', ' ');
  std::istringstream in(t);
  std::vector<double> out;
  for (std::string tok; in >> tok;) out.push_back(parse_number(src, n, what, tok));
  if (out.size() != count) src.fail(n, cat(what, ": expected ", count, " numbers, got '", text, "'"));
  return out;
}

bool parse_bool(const XmlSource& src, const pugi::xml_node& n, const std::string& what, const std::string& text) {
  std::string t;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c)))
      t += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (t == "true" || t == "1" || t == "yes") return true;
  if (t == "false" || t == "0" || t == "no") return false;
  src.fail(n, cat(what, ": expected true or false, got '", text, "'"));
}

// the attributes each element accepts; anything else is an error
void check_attributes(const XmlSource& src, const pugi::xml_node& n, const std::vector<const char*>& allowed) {
  for (auto a : n.attributes())
    for (auto b = a.next_attribute(); b; b = b.next_attribute())
      if (std::string(a.name()) == b.name())
        src.fail(n, cat("<", n.name(), ">: attribute '", a.name(), "' given twice"));
  const std::string tag = n.name();
  if (tag != "robot" && tag != "ussr" && tag != "terrain")
    for (auto c : n.children())
      if (c.type() == pugi::node_element)
        src.fail(c, cat("<", c.name(), "> inside <", n.name(), ">: <", n.name(), "> has no child elements"));
  for (auto a : n.attributes()) {
    bool ok = std::any_of(allowed.begin(), allowed.end(), [&](const char* s) { return std::string(s) == a.name(); });
    if (!ok) {
      std::string list;
      for (const char* s : allowed) list += (list.empty() ? "" : ", ") + std::string(s);
      src.fail(n, cat("<", n.name(), ">: unknown attribute '", a.name(), "' (allowed: ", list, ")"));
    }
  }
}

double num_attr(const XmlSource& src, const pugi::xml_node& n, const char* name) {
  return parse_number(src, n, cat("<", n.name(), "> ", name), attr(n, name));
}

bool is_regular_file(const std::string& path) {
  struct stat st{};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string read_file(const std::string& path) {
  // a regular file of bounded size: /dev/zero or a FIFO would read without end or block
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) throw DescriptionError(path, 0, "cannot open file (missing or unreadable)");
  if (!S_ISREG(st.st_mode)) throw DescriptionError(path, 0, "not a regular file (a device, FIFO or directory)");
  if (st.st_size > kMaxFileBytes)
    throw DescriptionError(path, 0,
                           cat("file of ", st.st_size, " bytes, more than the ", kMaxFileBytes,
                               " a description or parameter file may have"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DescriptionError(path, 0, "cannot open file (missing or unreadable)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

namespace {

// Length of the valid UTF-8 sequence at s[i], or 0 (overlong forms, surrogates and code points
// past U+10FFFF are invalid too).
size_t utf8_length(const unsigned char* s, size_t i, size_t n) {
  unsigned char c = s[i];
  if (c < 0x80) return 1;
  size_t len = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
  if (len == 0 || i + len > n) return 0;
  for (size_t k = 1; k < len; ++k)
    if ((s[i + k] & 0xC0) != 0x80) return 0;
  if (c == 0xE0 && s[i + 1] < 0xA0) return 0;   // overlong
  if (c == 0xED && s[i + 1] >= 0xA0) return 0;  // surrogate
  if (c == 0xF0 && s[i + 1] < 0x90) return 0;   // overlong
  if (c == 0xF4 && s[i + 1] >= 0x90) return 0;  // past U+10FFFF
  return len;
}

bool valid_utf8(const char* text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text);
  size_t n = std::char_traits<char>::length(text);
  for (size_t i = 0; i < n;) {
    size_t len = utf8_length(s, i, n);
    if (len == 0) return false;
    i += len;
  }
  return true;
}

// Every name and value of the document must be UTF-8: they become Python strings (module names,
// types, labels, controller arguments) and parts of error messages. pugixml has converted a file
// that declares another encoding (e.g. ISO-8859-1) already; raw bytes pass through unchecked.
struct Utf8Check : pugi::xml_tree_walker {  // traverse() walks the tree without recursion
  pugi::xml_node bad;
  bool for_each(pugi::xml_node& n) override {
    bool ok = valid_utf8(n.name()) && valid_utf8(n.value());
    for (pugi::xml_attribute a : n.attributes()) ok = ok && valid_utf8(a.name()) && valid_utf8(a.value());
    if (!ok) bad = n;
    return ok;
  }
};

}  // namespace

pugi::xml_document parse_xml(const XmlSource& src) {
  pugi::xml_document doc;
  pugi::xml_parse_result r =
      doc.load_buffer(src.text->data(), src.text->size(), pugi::parse_default | pugi::parse_ws_pcdata_single);
  if (!r) throw DescriptionError(src.name, src.line_of(r.offset), cat("not well-formed XML: ", r.description()));
  Utf8Check check;
  if (!doc.traverse(check))
    src.fail(check.bad,
             "text that is not valid UTF-8 (a file in another encoding must declare it, e.g. "
             "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>)");
  return doc;
}

}  // namespace ussr
