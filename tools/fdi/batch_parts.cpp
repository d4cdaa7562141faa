#include "batch_parts.h"

#include <fstream>
#include <set>
#include <sstream>

#include "fdi/core/input_error.h"
#include "fdi/model/sha256.h"

namespace fdi::cli {

std::string file_sha256(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "cannot read the file");
  std::ostringstream s;
  s << f.rdbuf();
  return sha256_hex(s.str());
}

json input_checksums(const std::vector<std::string>& files) {
  json a = json::array();
  for (const auto& p : files) a.push_back({{"file", p}, {"sha256", file_sha256(p)}});
  return a;
}

json part_file(const std::string& format, const json& command, const json& inputs, const Shard& shard,
               std::size_t count, const ItemResults& r) {
  json results = json::array();
  for (std::size_t p = 0; p < r.items.size(); ++p)
    results.push_back({{"item", r.items[p]}, {"result", json::parse(r.results[p])}});
  return {{"format", format}, {"command", command}, {"inputs", inputs}, {"shard", {shard.k, shard.n}},
          {"items", count}, {"results", results}};
}

namespace {

// The most items one batch may hold: a part file is read whole, so a count beyond this is a
// hand-made or damaged file, refused before any memory is sized from it.
constexpr std::size_t kMaxItems = 1000000000;

}  // namespace

JoinedParts join_parts(const std::vector<std::string>& paths, const std::vector<json>& files, const std::string& format) {
  JoinedParts j;
  j.first = paths.front();
  const json& head = files.front();
  for (std::size_t p = 0; p < files.size(); ++p)
    for (const char* key : {"command", "inputs", "shard", "items", "results"})
      if (!files[p].contains(key)) throw InputError(paths[p], key, "missing");
  // Everything memory is sized from is checked first: the count of items (a bound, the same in
  // every part, the total of the results lists), N of the shards (at most the parts given).
  const json& items = head["items"];
  if (!items.is_number_unsigned()) throw InputError(j.first, "items", "must be a count (an integer >= 0)");
  if (items.get<std::size_t>() > kMaxItems)
    throw InputError(j.first, "items", "more than " + std::to_string(kMaxItems) + " items");
  const std::size_t count = items.get<std::size_t>();
  const json& head_shard = head["shard"];
  if (!head_shard.is_array() || head_shard.size() != 2 || !head_shard[1].is_number_integer())
    throw InputError(j.first, "shard", "must be [k, N]");
  const long long n_given = head_shard[1].get<long long>();
  if (n_given < 1) throw InputError(j.first, "shard", "N must be >= 1");
  if (n_given > static_cast<long long>(kMaxItems)) throw InputError(j.first, "shard", "N out of range (more than " + std::to_string(kMaxItems) + " shards)");
  const int n = static_cast<int>(n_given);
  std::set<int> seen;
  std::size_t total = 0;
  for (std::size_t p = 0; p < files.size(); ++p) {
    const json& f = files[p];
    const std::string& path = paths[p];
    if (f.value("format", "") != format) throw InputError(path, "format", "not " + format + " as " + j.first);
    if (f["command"] != head["command"])
      throw InputError(path, "command", "computed with other options than " + j.first + " (" + head["command"].dump() + ")");
    if (f["inputs"] != head["inputs"]) throw InputError(path, "inputs", "computed from other inputs than " + j.first);
    if (f["items"] != head["items"]) throw InputError(path, "items", "a batch of another size than " + j.first);
    const json& sh = f["shard"];
    if (!sh.is_array() || sh.size() != 2 || !sh[0].is_number_integer() || !sh[1].is_number_integer())
      throw InputError(path, "shard", "must be [k, N]");
    if (sh[1].get<long long>() != n_given)
      throw InputError(path, "shard", "not a shard of " + std::to_string(n) + " as " + j.first);
    const long long k = sh[0].get<long long>();
    if (k < 1 || k > n) throw InputError(path, "shard", "k out of range");
    if (!seen.insert(static_cast<int>(k)).second)
      throw InputError(path, "shard", "shard " + std::to_string(k) + "/" + std::to_string(n) + " given twice");
    if (!f["results"].is_array()) throw InputError(path, "results", "must be an array");
    total += f["results"].size();
  }
  // The shards are distinct and within 1..N: N > the parts given means one is missing (the lowest
  // is named, found among the first parts-given + 1 numbers).
  for (int k = 1; k <= n && k <= static_cast<int>(files.size()) + 1; ++k)
    if (!seen.count(k))
      throw UsageError("merge: shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing (the batch of " +
                       j.first + ")");
  if (total != count)
    throw InputError(j.first, "items", std::to_string(count) + " items, but the parts hold " + std::to_string(total) +
                                           " results (an incomplete or damaged part?)");
  j.results.assign(count, json());
  std::vector<char> have(count, 0);
  for (std::size_t p = 0; p < files.size(); ++p) {
    const json& f = files[p];
    const std::string& path = paths[p];
    const Shard shard{f["shard"][0].get<int>(), n};
    const json& list = f["results"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = "results[" + std::to_string(i) + "]";
      if (!list[i].is_object() || !list[i].contains("item") || !list[i]["item"].is_number_unsigned() || !list[i].contains("result"))
        throw InputError(path, key, "must be {\"item\": i, \"result\": ...}");
      const std::size_t item = list[i]["item"].get<std::size_t>();
      if (item >= count) throw InputError(path, key + ".item", "out of range (" + std::to_string(count) + " items)");
      if (!shard.owns(item))
        throw InputError(path, key + ".item", "item " + std::to_string(item) + " does not belong to shard " + std::to_string(shard.k));
      if (have[item]++) throw InputError(path, key + ".item", "item " + std::to_string(item) + " given twice");
      j.results[item] = list[i]["result"];
    }
  }
  for (std::size_t i = 0; i < count; ++i)
    if (!have[i]) throw UsageError("merge: item " + std::to_string(i) + " is in no part (an incomplete shard?)");
  for (const json& in : head["inputs"]) {
    const std::string file = in.value("file", "");
    if (file_sha256(file) != in.value("sha256", ""))
      throw InputError(file, "", "SHA-256 differs from the one the parts were computed from (" + j.first + ")");
  }
  j.command = head["command"];
  return j;
}

}  // namespace fdi::cli
