#include "saferl/train/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace saferl {
namespace {

constexpr char kMagic[8] = {'S', 'A', 'F', 'E', 'R', 'L', 'C', 'K'};
constexpr std::uint32_t kVersion = 1;

std::uint64_t fnv1a(const char* data, std::size_t size) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

template <class T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <class T>
T get(const std::string& in, std::size_t& pos, const std::string& path) {
  if (pos + sizeof(T) > in.size()) throw std::runtime_error("checkpoint " + path + " is truncated");
  T value;
  std::memcpy(&value, in.data() + pos, sizeof(T));
  pos += sizeof(T);
  return value;
}

}  // namespace

std::uint64_t parameter_hash(const Eigen::VectorXd& parameters) {
  return fnv1a(reinterpret_cast<const char*>(parameters.data()), sizeof(double) * static_cast<std::size_t>(parameters.size()));
}

void write_checkpoint(const std::string& path, const CheckpointData& data) {
  std::string payload;
  put(payload, static_cast<std::uint64_t>(data.size()));
  for (const auto& [name, values] : data) {
    put(payload, static_cast<std::uint64_t>(name.size()));
    payload += name;
    put(payload, static_cast<std::uint64_t>(values.size()));
    payload.append(reinterpret_cast<const char*>(values.data()), sizeof(double) * static_cast<std::size_t>(values.size()));
  }
  std::string file(kMagic, sizeof(kMagic));
  put(file, kVersion);
  put(file, static_cast<std::uint64_t>(payload.size()));
  file += payload;
  put(file, fnv1a(payload.data(), payload.size()));

  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write checkpoint " + temporary);
  std::size_t written = 0;
  while (written < file.size()) {
    const ssize_t n = ::write(fd, file.data() + written, file.size() - written);
    if (n <= 0) {
      ::close(fd);
      throw std::runtime_error("error writing checkpoint " + temporary);
    }
    written += static_cast<std::size_t>(n);
  }
  // on disk before the rename: a crash leaves either the old checkpoint or the new one
  if (::fsync(fd) != 0 || ::close(fd) != 0) throw std::runtime_error("error flushing checkpoint " + temporary);
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + temporary + " to " + path);
}

CheckpointData read_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("no checkpoint at " + path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_checkpoint(buffer.str(), path);
}

CheckpointData parse_checkpoint(const std::string& file, const std::string& path) {
  if (file.size() < sizeof(kMagic) || std::memcmp(file.data(), kMagic, sizeof(kMagic)) != 0)
    throw std::runtime_error("checkpoint " + path + " is not a saferl checkpoint (bad magic)");
  std::size_t pos = sizeof(kMagic);
  const auto version = get<std::uint32_t>(file, pos, path);
  if (version != kVersion)
    throw std::runtime_error("checkpoint " + path + " has version " + std::to_string(version) + ", expected " +
                             std::to_string(kVersion));
  const auto length = get<std::uint64_t>(file, pos, path);
  if (pos + length + sizeof(std::uint64_t) != file.size())
    throw std::runtime_error("checkpoint " + path + " is truncated or has trailing bytes (" +
                             std::to_string(file.size()) + " bytes, header says " +
                             std::to_string(pos + length + sizeof(std::uint64_t)) + ")");
  const std::string payload = file.substr(pos, length);
  std::size_t end = pos + length;
  const auto checksum = get<std::uint64_t>(file, end, path);
  if (checksum != fnv1a(payload.data(), payload.size()))
    throw std::runtime_error("checkpoint " + path + " is corrupt (checksum mismatch)");
  CheckpointData data;
  std::size_t p = 0;
  const auto count = get<std::uint64_t>(payload, p, path);
  for (std::uint64_t e = 0; e < count; ++e) {
    const auto name_size = get<std::uint64_t>(payload, p, path);
    if (p + name_size > payload.size()) throw std::runtime_error("checkpoint " + path + " is malformed");
    const std::string name = payload.substr(p, name_size);
    p += name_size;
    const auto n = get<std::uint64_t>(payload, p, path);
    if (p + n * sizeof(double) > payload.size()) throw std::runtime_error("checkpoint " + path + " is malformed");
    Eigen::VectorXd values(static_cast<Eigen::Index>(n));
    std::memcpy(values.data(), payload.data() + p, n * sizeof(double));
    p += n * sizeof(double);
    data[name] = std::move(values);
  }
  return data;
}

const Eigen::VectorXd& checkpoint_entry(const CheckpointData& data, const std::string& name, Eigen::Index size) {
  const auto it = data.find(name);
  if (it == data.end()) throw std::runtime_error("checkpoint has no entry '" + name + "'");
  if (size >= 0 && it->second.size() != size)
    throw std::runtime_error("checkpoint entry '" + name + "' has " + std::to_string(it->second.size()) +
                             " values, expected " + std::to_string(size) + " (was the config changed?)");
  return it->second;
}

}  // namespace saferl
