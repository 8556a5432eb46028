// SPDX-License-Identifier: MIT
#include "ussr/module_types.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "ussr/config.h"
#include "ussr/error.h"

namespace ussr {

namespace {
const std::vector<std::string> kAtronWords = {"plain",  "super",      "realistic", "gentle",
                                              "smooth", "rubberRing", "radio",     "halfDuplex", "limited"};

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}
bool has(const std::vector<std::string>& v, const char* w) {
  return std::find(v.begin(), v.end(), w) != v.end();
}
}  // namespace

std::vector<std::string> known_module_types() {
  std::vector<std::string> out{"ATRON"};
  for (const auto& w : kAtronWords) out.push_back("ATRON " + w);
  out.push_back("MTRAN");
  return out;
}

ModuleType parse_module_type(const std::string& text, bool legacy) {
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
  AtronParams& p = t.atron;
  // motor variants, USSR precedence super > realistic > gentle > plain (ussr-facts 2.4)
  bool plain = has(t.words, "plain") || (legacy && !has(t.words, "super") && !has(t.words, "realistic") &&
                                          !has(t.words, "gentle"));
  if (has(t.words, "super")) {
    p.max_torque = 500.0, p.max_speed = 2.0, p.brake_torque = 500.0;
  } else if (has(t.words, "realistic")) {
    // defaults of AtronParams are the realistic model
  } else if (has(t.words, "gentle")) {
    p.max_torque = 1.0, p.brake_torque = 1.0;
  } else if (plain) {
    p.max_torque = 500.0, p.max_speed = 4.0, p.brake_torque = 500.0;
  }
  if (has(t.words, "smooth")) {
    // glass surface and the smaller mesh radius (0.9 instead of 0.935)
    p.friction_scale = 0.1;
    p.ring_scale = p.south_scale = 0.9 / 0.935;
  }
  if (has(t.words, "rubberRing")) p.ring_scale = 1.05, p.south_scale = 0.95;
  // joint stops +-90 degrees around the initial angle (paper Sect. 5.2: gait tables of such modules)
  if (has(t.words, "limited")) p.limit_deg = 90.0;
  t.radio = has(t.words, "radio");
  t.half_duplex = has(t.words, "halfDuplex");
  return t;
}

Material material_by_name(const std::string& name) {
  // ATRON-versus-plane friction: USSR overrides rubber to mu 1; other entries from the jME table
  struct Entry { const char* name; double mu, bounce; };
  static const Entry table[] = {{"rubber", 1.0, 0.01}, {"concrete", 1.0, 0.01}, {"wood", 0.65, 0.01},
                                {"ice", 0.002, 0.01},  {"glass", 0.1, 0.01},    {"iron", 0.5, 0.01},
                                {"granite", 0.3, 0.01}, {"default", 1.0, 0.01}};
  std::string low = name;
  std::transform(low.begin(), low.end(), low.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const auto& e : table)
    if (low == e.name) return Material{e.name, e.mu, e.bounce};
  throw std::invalid_argument(cat("unknown ground material '", name, "'; known: ", join(material_names(), ", ")));
}

std::vector<std::string> material_names() {
  return {"rubber", "concrete", "wood", "ice", "glass", "iron", "granite", "default"};
}

}  // namespace ussr
