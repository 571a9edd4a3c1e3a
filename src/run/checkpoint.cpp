#include "saferl/run/checkpoint.hpp"

#include <filesystem>

#include "saferl/io/files.hpp"

#include <cmath>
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

  // complete on disk before it replaces the old one: a crash or a full disk leaves either the old
  // checkpoint or the new one
  write_file_atomically(path, file);
}

CheckpointData read_checkpoint(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("no checkpoint at " + path);
  return parse_checkpoint(read_file(path), path);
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
  const auto malformed = [&](const std::string& what) {
    return std::runtime_error("checkpoint " + path + " is malformed: " + what);
  };
  const auto count = get<std::uint64_t>(payload, p, path);
  // every entry takes at least its two sizes: a count beyond that cannot be true (and must not
  // drive a loop or an allocation)
  if (count > payload.size() / (2 * sizeof(std::uint64_t))) throw malformed("entry count " + std::to_string(count));
  for (std::uint64_t e = 0; e < count; ++e) {
    const auto name_size = get<std::uint64_t>(payload, p, path);
    if (name_size > payload.size() - p) throw malformed("entry " + std::to_string(e) + "'s name runs past the end");
    const std::string name = payload.substr(p, name_size);
    p += name_size;
    const auto n = get<std::uint64_t>(payload, p, path);
    if (n > (payload.size() - p) / sizeof(double))
      throw malformed("entry '" + name + "' claims " + std::to_string(n) + " values, more than the file holds");
    if (data.count(name) != 0) throw malformed("entry '" + name + "' appears twice");
    Eigen::VectorXd values(static_cast<Eigen::Index>(n));
    if (n > 0) std::memcpy(values.data(), payload.data() + p, n * sizeof(double));
    p += n * sizeof(double);
    data[name] = std::move(values);
  }
  if (p != payload.size()) throw malformed(std::to_string(payload.size() - p) + " bytes after the last entry");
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

const Eigen::VectorXd& checkpoint_finite(const CheckpointData& data, const std::string& name, Eigen::Index size,
                                         bool non_negative) {
  const Eigen::VectorXd& v = checkpoint_entry(data, name, size);
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v(i)))
      throw std::runtime_error("checkpoint entry '" + name + "' holds a non-finite value at " + std::to_string(i));
    if (non_negative && v(i) < 0.0)
      throw std::runtime_error("checkpoint entry '" + name + "' holds a negative value at " + std::to_string(i));
  }
  return v;
}

std::int64_t checkpoint_integer(const CheckpointData& data, const std::string& name, std::int64_t low, std::int64_t high) {
  const double v = checkpoint_entry(data, name, 1)(0);
  if (!(v >= static_cast<double>(low) && v <= static_cast<double>(high)) || v != std::floor(v))
    throw std::runtime_error("checkpoint entry '" + name + "' must be a whole number in [" + std::to_string(low) + ", " +
                             std::to_string(high) + "], got " + std::to_string(v));
  return static_cast<std::int64_t>(v);
}

}  // namespace saferl
