#include "coupling/scene_reader.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

namespace scene {

struct Doc {
  std::string file;
  toml::table root;
  std::set<std::string> used;  // full dotted keys that were read
};

namespace {

const toml::table* as_table(const void* p) { return static_cast<const toml::table*>(p); }

std::string show(const toml::node& n) {
  std::ostringstream o;
  if (auto s = n.as_string()) o << '"' << s->get() << '"';
  else if (n.is_table()) o << "a table";
  else if (n.is_array_of_tables()) o << "an array of tables";
  else n.visit([&](auto&& v) { o << v; });
  std::string r = o.str();
  if (r.size() > 80) r = r.substr(0, 77) + "...";
  return r;
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date/time";
  }
}

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + v[i] + "\"";
  return s;
}

}  // namespace

std::string Range::describe() const {
  const bool lo = min > -1e299, hi = max < 1e299;
  if (lo && hi) return std::string(min_inclusive ? "[" : "(") + fmt(min) + ", " + fmt(max) + (max_inclusive ? "]" : ")");
  if (lo) return std::string(min_inclusive ? ">= " : "> ") + fmt(min);
  if (hi) return std::string(max_inclusive ? "<= " : "< ") + fmt(max);
  return "any finite number";
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_inclusive ? v < min : v <= min) return false;
  if (max_inclusive ? v > max : v >= max) return false;
  return true;
}

Table::Table(std::shared_ptr<Doc> doc, const void* node, std::string path)
    : doc_(std::move(doc)), node_(node), path_(std::move(path)) {}

const std::string& Table::file() const { return doc_->file; }

std::string Table::full(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

bool Table::has(const std::string& key) const { return as_table(node_)->contains(key); }

const void* Table::get(const std::string& key) const {
  const toml::node* n = as_table(node_)->get(key);
  if (n) doc_->used.insert(full(key));
  return n;
}

void Table::fail(const std::string& key, const std::string& what) const {
  throw SceneError(doc_->file + ": key '" + full(key) + "': " + what);
}

double Table::number(const std::string& key, const Range& r, const std::string& unit) const {
  const auto* n = static_cast<const toml::node*>(get(key));
  if (!n) fail(key, "missing; expected a number " + r.describe() + (unit.empty() ? "" : " (" + unit + ")"));
  double v = 0;
  if (auto i = n->as_integer()) v = double(i->get());
  else if (auto f = n->as_floating_point()) v = f->get();
  else fail(key, "value " + show(*n) + " is " + type_name(*n) + "; expected a number " + r.describe() + (unit.empty() ? "" : " (" + unit + ")"));
  if (!r.contains(v))
    fail(key, "value " + fmt(v) + " is out of range; accepted: " + r.describe() + (unit.empty() ? "" : " (" + unit + ")"));
  return v;
}

double Table::number_or(const std::string& key, double def, const Range& r, const std::string& unit) const {
  return has(key) ? number(key, r, unit) : def;
}

long Table::integer(const std::string& key, long min, long max) const {
  const auto* n = static_cast<const toml::node*>(get(key));
  const std::string acc = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!n) fail(key, "missing; expected " + acc);
  auto i = n->as_integer();
  if (!i) fail(key, "value " + show(*n) + " is " + type_name(*n) + "; expected " + acc);
  const long v = long(i->get());
  if (v < min || v > max) fail(key, "value " + std::to_string(v) + " is out of range; accepted: " + acc);
  return v;
}

long Table::integer_or(const std::string& key, long def, long min, long max) const {
  return has(key) ? integer(key, min, max) : def;
}

bool Table::boolean_or(const std::string& key, bool def) const {
  const auto* n = static_cast<const toml::node*>(get(key));
  if (!n) return def;
  auto b = n->as_boolean();
  if (!b) fail(key, "value " + show(*n) + " is " + type_name(*n) + "; expected true or false");
  return b->get();
}

std::string Table::string(const std::string& key) const {
  const auto* n = static_cast<const toml::node*>(get(key));
  if (!n) fail(key, "missing; expected a string");
  auto s = n->as_string();
  if (!s) fail(key, "value " + show(*n) + " is " + type_name(*n) + "; expected a string");
  return s->get();
}

std::string Table::string_or(const std::string& key, const std::string& def) const {
  return has(key) ? string(key) : def;
}

std::string Table::choice(const std::string& key, const std::vector<std::string>& accepted) const {
  if (!has(key)) fail(key, "missing; accepted: " + join(accepted));
  const auto* n = static_cast<const toml::node*>(get(key));
  auto s = n->as_string();
  if (!s) fail(key, "value " + show(*n) + " is " + type_name(*n) + "; accepted: " + join(accepted));
  for (const auto& a : accepted)
    if (a == s->get()) return a;
  fail(key, "value \"" + s->get() + "\" is not one of the accepted: " + join(accepted));
}

std::string Table::choice_or(const std::string& key, const std::string& def, const std::vector<std::string>& accepted) const {
  return has(key) ? choice(key, accepted) : def;
}

std::vector<double> Table::numbers(const std::string& key, const Range& r, const std::string& unit) const {
  const auto* n = static_cast<const toml::node*>(get(key));
  const std::string acc = "an array of numbers " + r.describe() + (unit.empty() ? "" : " (" + unit + ")");
  if (!n) fail(key, "missing; expected " + acc);
  auto a = n->as_array();
  if (!a) fail(key, "value " + show(*n) + " is " + type_name(*n) + "; expected " + acc);
  std::vector<double> out;
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::node& e = *a->get(k);
    double v = 0;
    if (auto i = e.as_integer()) v = double(i->get());
    else if (auto f = e.as_floating_point()) v = f->get();
    else fail(key, "element " + std::to_string(k) + " (" + show(e) + ") is " + type_name(e) + "; expected " + acc);
    if (!r.contains(v)) fail(key, "element " + std::to_string(k) + " = " + fmt(v) + " is out of range; accepted: " + r.describe());
    out.push_back(v);
  }
  return out;
}

std::array<double, 3> Table::vec3(const std::string& key, const Range& r, const std::string& unit) const {
  const auto v = numbers(key, r, unit);
  if (v.size() != 3) fail(key, "has " + std::to_string(v.size()) + " elements; expected 3 [x, y, z]" + (unit.empty() ? "" : " (" + unit + ")"));
  return {v[0], v[1], v[2]};
}

std::array<double, 3> Table::vec3_or(const std::string& key, std::array<double, 3> def, const Range& r,
                                     const std::string& unit) const {
  return has(key) ? vec3(key, r, unit) : def;
}

Table Table::table(const std::string& key) const {
  auto t = optional_table(key);
  if (!t) fail(key, "missing; expected a table [" + full(key) + "]");
  return *t;
}

std::optional<Table> Table::optional_table(const std::string& key) const {
  const auto* n = static_cast<const toml::node*>(get(key));
  if (!n) return std::nullopt;
  auto t = n->as_table();
  if (!t) fail(key, "value " + show(*n) + " is " + type_name(*n) + "; expected a table [" + full(key) + "]");
  return Table(doc_, t, full(key));
}

std::vector<Table> Table::array_of_tables(const std::string& key) const {
  std::vector<Table> out;
  const auto* n = static_cast<const toml::node*>(get(key));
  if (!n) return out;
  auto a = n->as_array();
  if (!a || !a->is_array_of_tables()) fail(key, "expected an array of tables [[" + full(key) + "]]");
  for (std::size_t k = 0; k < a->size(); ++k)
    out.push_back(Table(doc_, a->get(k)->as_table(), full(key) + "[" + std::to_string(k) + "]"));
  return out;
}

void Table::finish() const {
  std::vector<std::string> unknown;
  for (auto&& [k, v] : *as_table(node_)) {
    (void)v;
    const std::string key(k.str());
    if (!doc_->used.count(full(key))) unknown.push_back(key);
  }
  if (unknown.empty()) return;
  std::string also;
  for (std::size_t i = 1; i < unknown.size(); ++i) also += (i > 1 ? ", " : "") + unknown[i];
  fail(unknown.front(), "unknown key" + (also.empty() ? std::string() : " (also unknown: " + also + ")") +
                            "; check the spelling against docs/scene_schema.md");
}

SceneReader SceneReader::from_string(const std::string& text, const std::string& name) {
  SceneReader r;
  r.doc_ = std::make_shared<Doc>();
  r.doc_->file = name;
  try {
    r.doc_->root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << name << ":" << e.source().begin.line << ":" << e.source().begin.column << ": TOML syntax error: " << e.description();
    throw SceneError(o.str());
  }
  return r;
}

SceneReader SceneReader::from_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path + ": cannot open the scene file (missing or unreadable)");
  std::ostringstream s;
  s << in.rdbuf();
  if (s.str().size() > (8u << 20)) throw SceneError(path + ": scene file larger than 8 MiB; not a scene");
  return from_string(s.str(), path);
}

Table SceneReader::root() const { return Table(doc_, &doc_->root, ""); }
const std::string& SceneReader::file() const { return doc_->file; }

}  // namespace scene
