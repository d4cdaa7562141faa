// The part files of a sharded batch (`fdi thresholds|evaluate --shard k/N -o PART.json`, joined
// by `fdi merge PARTS... -o OUT`; select's parts are fdi-select-part/1, select_parts.h):
//
//   {"format": "fdi-thresholds-part/1" | "fdi-evaluate-part/1",
//    "command": {the command's arguments that decide the result},
//    "inputs": [{"file": path, "sha256": hex}, ...], "shard": [k, N], "items": count,
//    "results": [{"item": i, "result": {...}}, ...]}   (the shard's items, ascending)
//
// join_parts checks, each a bad-input error (exit 2) naming the part and key: the same format,
// command, inputs and N in every part, each shard 1..N given once, every item of a part in its
// shard and given once; and that every input still has its recorded SHA-256.
#pragma once

#include <string>
#include <vector>

#include "cli.h"
#include "fdi/core/input_error.h"
#include "work_items.h"

namespace fdi::cli {

// The SHA-256 (hex) of a file's bytes (InputError naming the file when it cannot be read).
std::string file_sha256(const std::string& path);
// [{"file": p, "sha256": ...}] for the given files.
json input_checksums(const std::vector<std::string>& files);

json part_file(const std::string& format, const json& command, const json& inputs, const Shard& shard,
               std::size_t count, const ItemResults& results);

struct JoinedParts {
  std::string first;            // the first part's path, for messages
  json command;                 // the recorded command arguments
  std::vector<json> results;    // every item's result, by item
};
// `files` are the parsed parts, `paths` their names; all of format `format`.
JoinedParts join_parts(const std::vector<std::string>& paths, const std::vector<json>& files, const std::string& format);

// The command's arguments recorded in the parts (InputError naming the first part's "command").
template <class Args>
Args recorded_arguments(const JoinedParts& parts, const std::string& command) {
  try {
    return parts.command.get<Args>();
  } catch (const json::exception& e) {
    throw InputError(parts.first, "command", "not the arguments of fdi " + command + ": " + e.what());
  }
}

// The end of a sharded command on the joined parts: its output exactly as one run writes it.
void merge_thresholds(const JoinedParts& parts, const std::string& out, bool as_json);
void merge_evaluate(const JoinedParts& parts, const std::string& out, bool as_json);

}  // namespace fdi::cli
