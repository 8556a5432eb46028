// SPDX-License-Identifier: MIT
#include "ussr/module_types.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "ussr/config.h"
#include "ussr/error.h"
#include "ussr/parameters.h"

namespace ussr {

namespace {
const std::vector<std::string> kAtronWords = {"plain",      "super", "realistic",  "gentle", "smooth",
                                              "rubberRing", "radio", "halfDuplex", "limited"};

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}
bool has(const std::vector<std::string>& v, const char* w) { return std::find(v.begin(), v.end(), w) != v.end(); }
}  // namespace

const std::vector<std::string>& atron_variant_words() { return kAtronWords; }

std::vector<std::string> known_module_types() {
  std::vector<std::string> out{"ATRON"};
  for (const auto& w : kAtronWords) out.push_back("ATRON " + w);
  out.push_back("MTRAN");
  return out;
}

ModuleType parse_module_type(const std::string& text, bool legacy) {
  return parse_module_type(text, legacy, default_parameters());
}

ModuleType parse_module_type(const std::string& text, bool legacy, const Parameters& params) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  USSR_THROW_UNLESS(!words.empty(), "empty module type; known types: ", join(known_module_types(), ", "));
  // legacy files may carry ";key=value" module properties after the type
  std::string family = words[0].substr(0, words[0].find(';'));
  USSR_THROW_UNLESS(family == "ATRON" || family == "MTRAN", "unknown module type '", text,
                    "'; known types: ATRON, MTRAN; ATRON variant words: ", join(kAtronWords, ", "));
  ModuleType t;
  t.text = text;
  t.atron = params.atron;
  t.mtran = params.mtran;
  if (family == "MTRAN") {
    // M-TRAN III has no variants (legacy ";key=value" properties are dropped)
    t.kind = ModuleKind::mtran;
    for (size_t i = 1; i < words.size(); ++i) {
      std::string w = words[i].substr(0, words[i].find(';'));
      USSR_THROW_UNLESS(w.empty(), "unknown MTRAN variant word '", w, "' in type '", text,
                        "'; MTRAN takes no variant words");
    }
    return t;
  }
  t.kind = ModuleKind::atron;
  for (size_t i = 1; i < words.size(); ++i) {
    std::string w = words[i].substr(0, words[i].find(';'));
    if (w.empty()) continue;
    USSR_THROW_UNLESS(has(kAtronWords, w.c_str()), "unknown ATRON variant word '", w, "' in type '", text,
                      "'; known words: ", join(kAtronWords, ", "));
    t.words.push_back(w);
  }
  // the variant words' fields from the parameters: one motor word by USSR precedence
  // super > realistic > gentle > plain (ussr-facts 2.4), then smooth, rubberRing, limited
  auto apply = [&](const char* word) {
    for (const auto& v : params.atron_variants)
      if (v.word == word) apply_atron_variant(t.atron, v);
  };
  bool plain = has(t.words, "plain") ||
               (legacy && !has(t.words, "super") && !has(t.words, "realistic") && !has(t.words, "gentle"));
  for (const char* motor : {"super", "realistic", "gentle"})
    if (has(t.words, motor)) {
      apply(motor);
      plain = false;
      break;
    }
  if (plain) apply("plain");
  for (const char* word : {"smooth", "rubberRing", "limited"})
    if (has(t.words, word)) apply(word);
  t.radio = has(t.words, "radio");
  t.half_duplex = has(t.words, "halfDuplex");
  return t;
}

Material material_by_name(const std::string& name) { return material_by_name(name, default_parameters().materials); }

std::vector<std::string> material_names() {
  std::vector<std::string> out;
  for (const auto& m : default_parameters().materials) out.push_back(m.name);
  return out;
}

}  // namespace ussr
