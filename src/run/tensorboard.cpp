#include "saferl/run/tensorboard.hpp"

#include <boost/crc.hpp>

#include <chrono>
#include <cstring>
#include <stdexcept>

#include "tensorboard_event.pb.h"

namespace saferl {

namespace {

namespace pb = saferl::tensorboard;

constexpr int kDataTypeString = 7;   // TensorBoard's DT_STRING
constexpr int kDataClassTensor = 2;  // TensorBoard's DATA_CLASS_TENSOR

std::string little_endian(std::uint64_t value, int bytes) {
  std::string out(static_cast<std::size_t>(bytes), '\0');
  for (int i = 0; i < bytes; ++i) out[static_cast<std::size_t>(i)] = static_cast<char>((value >> (8 * i)) & 0xffu);
  return out;
}

std::uint64_t read_little_endian(std::string_view bytes) {
  std::uint64_t value = 0;
  for (std::size_t i = bytes.size(); i-- > 0;) value = (value << 8) | static_cast<unsigned char>(bytes[i]);
  return value;
}

std::string serialized(const pb::Event& event) {
  std::string payload;
  if (!event.SerializeToString(&payload)) throw std::runtime_error("tensorboard: cannot serialise an event");
  return tensorboard_record(payload);
}

// each record of a file: its payload and where the record starts and ends
struct Record {
  std::string_view payload;
  std::size_t begin = 0, end = 0;
};

std::vector<Record> records(std::string_view bytes, const std::string& name) {
  std::vector<Record> out;
  std::size_t at = 0;
  while (at < bytes.size()) {
    const auto broken = [&](const std::string& why) {
      return std::runtime_error(name + ": TensorBoard record " + std::to_string(out.size() + 1) + " (byte " +
                                std::to_string(at) + ") " + why);
    };
    if (bytes.size() - at < 12) throw broken("is cut short in its header");
    const std::string_view length_bytes = bytes.substr(at, 8);
    if (read_little_endian(bytes.substr(at + 8, 4)) != masked_crc32c(length_bytes))
      throw broken("has a length whose CRC does not match");
    const std::uint64_t length = read_little_endian(length_bytes);
    if (length > bytes.size() - at - 12 || bytes.size() - at - 12 - length < 4) throw broken("is cut short in its data");
    const std::string_view payload = bytes.substr(at + 12, static_cast<std::size_t>(length));
    if (read_little_endian(bytes.substr(at + 12 + length, 4)) != masked_crc32c(payload))
      throw broken("has data whose CRC does not match");
    const std::size_t end = at + 16 + static_cast<std::size_t>(length);
    out.push_back(Record{payload, at, end});
    at = end;
  }
  return out;
}

pb::Event parse(const Record& record, std::size_t index, const std::string& name) {
  pb::Event event;
  if (!event.ParseFromArray(record.payload.data(), static_cast<int>(record.payload.size())))
    throw std::runtime_error(name + ": TensorBoard record " + std::to_string(index + 1) + " is not an event");
  return event;
}

}  // namespace

std::string tensorboard_tag(const std::string& column) {
  const auto starts = [&](const char* prefix) { return column.rfind(prefix, 0) == 0; };
  const char* group = starts("episode") ? "episode/"
                      : column == "env_steps" ? "progress/"
                      : column == "value_loss" || column == "cost_value_loss" ? "critic/"
                      : starts("time_") || column == "steps_per_second" ? "time/"
                                                                          : "update/";
  return group + column;
}

std::uint32_t crc32c(std::string_view bytes) {
  // Castagnoli's polynomial, reflected in and out, initial and final XOR all ones
  boost::crc_optimal<32, 0x1EDC6F41, 0xFFFFFFFF, 0xFFFFFFFF, true, true> crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

std::uint32_t masked_crc32c(std::string_view bytes) {
  const std::uint32_t c = crc32c(bytes);
  return ((c >> 15) | (c << 17)) + 0xa282ead8u;
}

std::string tensorboard_record(std::string_view payload) {
  const std::string length = little_endian(payload.size(), 8);
  std::string out = length + little_endian(masked_crc32c(length), 4);
  out.append(payload);
  out += little_endian(masked_crc32c(payload), 4);
  return out;
}

std::string tensorboard_start(double wall_time, const std::string& config_yaml) {
  pb::Event version;
  version.set_wall_time(wall_time);
  version.set_file_version("brain.Event:2");

  pb::Event config;
  config.set_wall_time(wall_time);
  config.set_step(0);
  pb::SummaryValue* value = config.mutable_summary()->add_value();
  value->set_tag("config");
  pb::SummaryMetadata* metadata = value->mutable_metadata();
  metadata->mutable_plugin_data()->set_plugin_name("text");
  metadata->set_data_class(kDataClassTensor);
  pb::Tensor* tensor = value->mutable_tensor();
  tensor->set_dtype(kDataTypeString);
  tensor->mutable_tensor_shape();  // a scalar string
  // Markdown: indented lines are shown as the YAML they are
  std::string text;
  std::size_t begin = 0;
  while (begin < config_yaml.size()) {
    const std::size_t end = config_yaml.find('\n', begin);
    const std::size_t stop = end == std::string::npos ? config_yaml.size() : end;
    text += "    " + config_yaml.substr(begin, stop - begin) + "\n";
    begin = stop + 1;
  }
  tensor->add_string_val(text);
  return serialized(version) + serialized(config);
}

std::string tensorboard_scalars(double wall_time, std::int64_t step, const std::vector<TensorBoardScalar>& values) {
  pb::Event event;
  event.set_wall_time(wall_time);
  event.set_step(step);
  pb::Summary* summary = event.mutable_summary();
  for (const TensorBoardScalar& s : values) {
    pb::SummaryValue* value = summary->add_value();
    value->set_tag(s.tag);
    value->set_simple_value(static_cast<float>(s.value));
  }
  return serialized(event);
}

std::vector<TensorBoardEvent> read_tensorboard_events(std::string_view bytes, const std::string& name) {
  std::vector<TensorBoardEvent> out;
  const std::vector<Record> all = records(bytes, name);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const pb::Event event = parse(all[i], i, name);
    TensorBoardEvent e;
    e.wall_time = event.wall_time();
    e.step = event.step();
    if (event.has_file_version()) e.file_version = event.file_version();
    if (event.has_summary()) {
      for (const pb::SummaryValue& v : event.summary().value()) {
        if (v.has_simple_value()) e.scalars.push_back(TensorBoardScalar{v.tag(), v.simple_value()});
        if (v.has_tensor() && v.tensor().dtype() == kDataTypeString && v.tensor().string_val_size() == 1)
          e.texts.emplace_back(v.tag(), v.tensor().string_val(0));
      }
    }
    out.push_back(std::move(e));
  }
  return out;
}

std::string tensorboard_keep_until(std::string_view bytes, std::int64_t last_step, const std::string& name) {
  std::string out;
  const std::vector<Record> all = records(bytes, name);
  // as saferl writes it: the file version first, then one event per iteration, in order
  if (all.empty()) throw std::runtime_error(name + " is empty");
  if (!parse(all[0], 0, name).has_file_version())
    throw std::runtime_error(name + " does not start with an events file's version record");
  std::int64_t next = 1;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::int64_t step = parse(all[i], i, name).step();
    if (step > last_step) continue;
    if (step >= 1) {
      if (step != next)
        throw std::runtime_error(name + " has the event of iteration " + std::to_string(step) + " where iteration " +
                                 std::to_string(next) + "'s belongs (a duplicated or missing step)");
      ++next;
    }
    out.append(bytes.substr(all[i].begin, all[i].end - all[i].begin));
  }
  if (next != last_step + 1)
    throw std::runtime_error(name + " holds the events of iterations 1.." + std::to_string(next - 1) + " of the checkpoint's " +
                             std::to_string(last_step));
  return out;
}

double tensorboard_wall_time() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace saferl
