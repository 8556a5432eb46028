// SPDX-License-Identifier: MIT
// Internal: helpers shared by the XML readers (line numbers, strict number parsing).
#pragma once
#include <pugixml.hpp>

#include <string>
#include <vector>

#include "ussr/error.h"

namespace ussr {

/// A document being read: its name for errors and its text for offset-to-line mapping.
struct XmlSource {
  std::string name;
  std::string base_dir;
  const std::string* text = nullptr;

  int line_of(ptrdiff_t offset) const;
  int line(const pugi::xml_node& n) const { return line_of(n.offset_debug()); }
  [[noreturn]] void fail(const pugi::xml_node& n, const std::string& what) const {
    throw DescriptionError(name, line(n), what);
  }
};

/// Parse the whole string as a double or fail with the element's line.
double parse_number(const XmlSource& src, const pugi::xml_node& n, const std::string& what, const std::string& text);

/// Parse exactly count whitespace or comma separated numbers.
std::vector<double> parse_numbers(const XmlSource& src, const pugi::xml_node& n, const std::string& what,
                                  const std::string& text, size_t count);

/// Parse true/false.
bool parse_bool(const XmlSource& src, const pugi::xml_node& n, const std::string& what, const std::string& text);

/// Fail unless every attribute of n is in allowed and none is given twice; elements other than
/// <ussr>, <robot> and <terrain> must have no child elements.
void check_attributes(const XmlSource& src, const pugi::xml_node& n, const std::vector<const char*>& allowed);

/// True if n has the attribute.
inline bool has_attr(const pugi::xml_node& n, const char* name) { return !n.attribute(name).empty(); }

/// The attribute's text ("" if absent).
inline std::string attr(const pugi::xml_node& n, const char* name) { return n.attribute(name).value(); }

/// The attribute parsed as one finite number, or fail naming "<element> name".
double num_attr(const XmlSource& src, const pugi::xml_node& n, const char* name);

/// The largest description or parameter file read [bytes].
constexpr long long kMaxFileBytes = 16LL << 20;

/// Read a regular file of at most kMaxFileBytes into a string, or throw DescriptionError (never
/// blocks on a FIFO or reads a device without end).
std::string read_file(const std::string& path);

/// True if path names a regular file (stat only: opening a FIFO to test it would block).
bool is_regular_file(const std::string& path);

/// Parse XML text or throw DescriptionError with the line of the syntax error.
pugi::xml_document parse_xml(const XmlSource& src);

}  // namespace ussr
