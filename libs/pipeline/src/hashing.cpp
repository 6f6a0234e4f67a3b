#include "sphworks/pipeline/hashing.hpp"

#include "sphworks/core/error.hpp"

#include <openssl/evp.h>

#include <fstream>
#include <memory>

namespace sphworks::pipeline {
namespace {

class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
      throw Error("OpenSSL: cannot start a SHA-256 digest");
  }
  void update(const char* data, std::size_t n) {
    if (EVP_DigestUpdate(ctx_.get(), data, n) != 1) throw Error("OpenSSL: SHA-256 update failed");
  }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    if (EVP_DigestFinal_ex(ctx_.get(), md, &n) != 1) throw Error("OpenSSL: SHA-256 failed");
    static const char* digits = "0123456789abcdef";
    std::string out;
    for (unsigned int i = 0; i < n; ++i) {
      out += digits[md[i] >> 4];
      out += digits[md[i] & 15];
    }
    return out;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx_;
};

bool is_instance_list(const std::string& key) {
  return key.size() > 2 && key.compare(key.size() - 2, 2, ".*") == 0;
}

}  // namespace

std::string sha256_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return "missing";
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot be read; check its permissions");
  Sha256 h;
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    h.update(buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  return h.hex();
}

std::string sha256_text(const std::string& text) {
  Sha256 h;
  h.update(text.data(), text.size());
  return h.hex();
}

KeyRecord read_key_record(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot be read (a stage's key record)");
  KeyRecord r;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const auto eq = line.find(" = ");
    if (eq == std::string::npos)
      throw InputError(file.string() + ":" + std::to_string(n) +
                       ": not a key record line \"key = value\"; delete the file to run the "
                       "stage again");
    r[line.substr(0, eq)] = line.substr(eq + 3);
  }
  return r;
}

std::string describe_keys(const std::vector<std::string>& keys, const io::CaseConfig& config) {
  std::string out;
  for (const auto& key : keys) {
    const std::string value = config.value_text(key);
    out += key + " = " + value + "\n";
    if (is_instance_list(key) || value.empty()) continue;
    const auto* spec = config.table().find(key);
    if (spec && spec->type == io::ParamType::Path)
      out += "  sha256 " + sha256_file(config.path(key)) + "\n";
  }
  return out;
}

std::string describe_all_keys(const io::CaseConfig& config) {
  // Every set or defaulted key, so a new instance shows through its keys.
  std::vector<std::string> keys;
  for (const auto& [key, value] : config.resolved()) keys.push_back(key);
  return describe_keys(keys, config);
}

}  // namespace sphworks::pipeline
