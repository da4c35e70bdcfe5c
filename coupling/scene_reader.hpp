#pragma once
// Typed, validated access to one table of a TOML scene file (DESIGN section 8).
// Every read names the file, the dotted key, the value found and what is accepted when it fails;
// finish() rejects keys that nobody read (unknown keys are errors, not silently ignored).
//
//   SceneReader r = SceneReader::from_file("data/scenes/x.toml");   // throws SceneError
//   Table fluid = r.root().table("fluid");                            // required sub-table
//   double nu = fluid.number("viscosity", {.min = 0, .min_inclusive = false}, "Pa s");
//   double rho = fluid.number_or("density", 1000.0, {.min = 0, .min_inclusive = false}, "kg/m^3");
//   std::string m = coll.choice_or("model", "trt", {"bgk", "trt"});
//   fluid.finish();   // unknown keys in [fluid] -> SceneError
#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace scene {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Range {
  double min = -1e300, max = 1e300;
  bool min_inclusive = true, max_inclusive = true;
  std::string describe() const;
  bool contains(double v) const;
};

struct Doc;  // the parsed file (hidden: toml++ stays in one .cpp)

class Table {
 public:
  // Dotted path of this table, e.g. "effects.rheology"; "" for the root.
  const std::string& path() const { return path_; }
  const std::string& file() const;
  bool has(const std::string& key) const;

  double number(const std::string& key, const Range& r = {}, const std::string& unit = "") const;
  double number_or(const std::string& key, double def, const Range& r = {}, const std::string& unit = "") const;
  long integer(const std::string& key, long min, long max) const;
  long integer_or(const std::string& key, long def, long min, long max) const;
  bool boolean_or(const std::string& key, bool def) const;
  std::string string(const std::string& key) const;
  std::string string_or(const std::string& key, const std::string& def) const;
  std::string choice(const std::string& key, const std::vector<std::string>& accepted) const;
  std::string choice_or(const std::string& key, const std::string& def, const std::vector<std::string>& accepted) const;
  std::array<double, 3> vec3(const std::string& key, const Range& r = {}, const std::string& unit = "") const;
  std::array<double, 3> vec3_or(const std::string& key, std::array<double, 3> def, const Range& r = {},
                                const std::string& unit = "") const;
  std::vector<double> numbers(const std::string& key, const Range& r = {}, const std::string& unit = "") const;

  Table table(const std::string& key) const;                     // required sub-table
  std::optional<Table> optional_table(const std::string& key) const;
  std::vector<Table> array_of_tables(const std::string& key) const;  // [[key]] blocks, may be empty

  // Throws SceneError listing keys of this table that were never read.
  void finish() const;
  // An error about `key` of this table, in the loader's standard wording.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  friend class SceneReader;
  Table(std::shared_ptr<Doc> doc, const void* node, std::string path);
  std::string full(const std::string& key) const;
  const void* get(const std::string& key) const;  // marks the key used; nullptr if absent
  std::shared_ptr<Doc> doc_;
  const void* node_;  // toml::table*
  std::string path_;
};

class SceneReader {
 public:
  static SceneReader from_file(const std::string& path);
  static SceneReader from_string(const std::string& text, const std::string& name = "<string>");
  Table root() const;
  const std::string& file() const;

 private:
  std::shared_ptr<Doc> doc_;
};

}  // namespace scene
