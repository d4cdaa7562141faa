#include "batch_parts.h"

#include <fstream>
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

JoinedParts join_parts(const std::vector<std::string>& paths, const std::vector<json>& files, const std::string& format) {
  JoinedParts j;
  j.first = paths.front();
  const json& head = files.front();
  for (std::size_t p = 0; p < files.size(); ++p)
    for (const char* key : {"command", "inputs", "shard", "items", "results"})
      if (!files[p].contains(key)) throw InputError(paths[p], key, "missing");
  std::size_t count = 0;
  int n = 0;
  try {
    count = head.at("items").get<std::size_t>();
    n = head.at("shard").at(1).get<int>();
  } catch (const json::exception& e) {
    throw InputError(j.first, "shard", std::string("must be [k, N] with a count of items: ") + e.what());
  }
  if (n < 1) throw InputError(j.first, "shard", "N must be >= 1");
  std::vector<int> seen(static_cast<std::size_t>(n) + 1, 0);
  j.results.assign(count, json());
  std::vector<char> have(count, 0);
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
    const int k = sh[0].get<int>();
    if (sh[1].get<int>() != n) throw InputError(path, "shard", "not a shard of " + std::to_string(n) + " as " + j.first);
    if (k < 1 || k > n) throw InputError(path, "shard", "k out of range");
    if (seen[static_cast<std::size_t>(k)]++)
      throw InputError(path, "shard", "shard " + std::to_string(k) + "/" + std::to_string(n) + " given twice");
    const Shard shard{k, n};
    const json& list = f["results"];
    if (!list.is_array()) throw InputError(path, "results", "must be an array");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = "results[" + std::to_string(i) + "]";
      if (!list[i].is_object() || !list[i].contains("item") || !list[i]["item"].is_number_unsigned() || !list[i].contains("result"))
        throw InputError(path, key, "must be {\"item\": i, \"result\": ...}");
      const std::size_t item = list[i]["item"].get<std::size_t>();
      if (item >= count) throw InputError(path, key + ".item", "out of range (" + std::to_string(count) + " items)");
      if (!shard.owns(item))
        throw InputError(path, key + ".item", "item " + std::to_string(item) + " does not belong to shard " + std::to_string(k));
      if (have[item]++) throw InputError(path, key + ".item", "item " + std::to_string(item) + " given twice");
      j.results[item] = list[i]["result"];
    }
  }
  for (int k = 1; k <= n; ++k)
    if (!seen[static_cast<std::size_t>(k)])
      throw UsageError("merge: shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing (the batch of " +
                       j.first + ")");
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
