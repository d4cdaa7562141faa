// Errors in user input files (model, scenario, design, log, estimation and structure files).
//
// Every message names the file, the key (e.g. "matrices.A[2][1]") and the problem, formatted
// "<file>: <key>: <problem>". Command-line tools turn it into exit status 2 with nothing written.
#pragma once

#include <stdexcept>
#include <string>

namespace fdi {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string key, std::string problem)
      : std::runtime_error(format(file, key, problem)),
        file_(std::move(file)), key_(std::move(key)), problem_(std::move(problem)) {}

  const std::string& file() const noexcept { return file_; }
  const std::string& key() const noexcept { return key_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  static std::string format(const std::string& f, const std::string& k, const std::string& p) {
    std::string s = f.empty() ? std::string("<input>") : f;
    if (!k.empty()) s += ": " + k;
    return s + ": " + p;
  }
  std::string file_, key_, problem_;
};

}  // namespace fdi
