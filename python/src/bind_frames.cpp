// Bindings of the frame decoder (gyro/frame_decoder.h): bytes from the
// device -> frames, for people who write their own capture.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "gyro/frame_decoder.h"

namespace gyrodrift {
namespace {

constexpr std::array<const char*, gyro::kFrameKindCount> kKindNames{
    "paper", "extended", "identity", "calibration", "ack", "rate", "temperature", "imu"};

template <typename T, std::size_t N>
py::list list_of(const T (&values)[N]) {
  py::list l;
  for (const T& v : values) l.append(v);
  return l;
}

py::dict frame_dict(const gyro::DecodedFrame& f) {
  py::dict d;
  d["kind"] = kKindNames[static_cast<std::size_t>(f.kind())];
  d["offset"] = f.offset;
  d["size"] = f.size();
  std::visit(
      [&](const auto& fr) {
        using T = std::decay_t<decltype(fr)>;
        if constexpr (std::is_same_v<T, gyro::wire::PaperFrame>) {
          d["yaw_binary16"] = fr.yaw_binary16;
          d["yaw_deg"] = gyro::yaw_deg(fr);
        } else if constexpr (std::is_same_v<T, gyro::wire::ExtendedFrame>) {
          d["seq"] = fr.seq;
          d["t_us"] = fr.t_us;
          d["yaw_udeg"] = fr.yaw_udeg;
          d["flags"] = fr.flags;
          d["yaw_deg"] = gyro::yaw_deg(fr);
        } else if constexpr (std::is_same_v<T, gyro::wire::IdentityFrame>) {
          d["fw_major"] = fr.fw_major;
          d["fw_minor"] = fr.fw_minor;
          d["fw_patch"] = fr.fw_patch;
          d["samples"] = fr.samples;
          d["interval_us"] = fr.interval_us;
          d["fs_sel"] = fr.fs_sel;
          d["dlpf_cfg"] = fr.dlpf_cfg;
          d["who_am_i"] = fr.who_am_i;
          d["flags"] = fr.flags;
        } else if constexpr (std::is_same_v<T, gyro::wire::CalibrationFrame>) {
          d["status"] = fr.status;
          d["samples"] = fr.samples;
          d["interval_us"] = fr.interval_us;
          d["bias_sum"] = fr.bias_sum;
          d["spread_mlsb"] = fr.spread_mlsb;
        } else if constexpr (std::is_same_v<T, gyro::wire::AckFrame>) {
          d["command"] = fr.command;
          d["status"] = fr.status;
        } else if constexpr (std::is_same_v<T, gyro::wire::RateFrame>) {
          d["seq"] = fr.seq;
          d["raw_z"] = fr.raw_z;
        } else if constexpr (std::is_same_v<T, gyro::wire::TemperatureFrame>) {
          d["cal_temp_raw"] = fr.cal_temp_raw;
          d["temp_raw"] = fr.temp_raw;
          d["calibrations"] = fr.calibrations;
          d["flags"] = fr.flags;
        } else if constexpr (std::is_same_v<T, gyro::wire::ImuFrame>) {
          d["seq"] = fr.seq;
          d["accel"] = list_of(fr.accel);
          d["temp_raw"] = fr.temp_raw;
          d["gyro"] = list_of(fr.gyro);
        }
      },
      f.frame);
  return d;
}

py::list frames_list(const std::vector<gyro::DecodedFrame>& frames) {
  py::list l;
  for (const gyro::DecodedFrame& f : frames) l.append(frame_dict(f));
  return l;
}

/// The bytes of a bytes-like object (bytes, bytearray, memoryview of bytes).
py::bytes bytes_of(py::handle obj) {
  if (py::isinstance<py::str>(obj))
    raise_invalid("data: expected bytes (e.g. serial.read()), got str; encode it or use bytes.fromhex()");
  if (py::isinstance<py::int_>(obj))  // bytes(5) would be five zero bytes
    raise_invalid("data: expected a bytes-like object, got int");
  try {
    return py::bytes(py::reinterpret_borrow<py::object>(py::module_::import("builtins").attr("bytes")(obj)));
  } catch (py::error_already_set&) {
    raise_invalid("data: expected a bytes-like object, got " +
                  std::string(py::str(py::type::of(obj).attr("__name__"))));
  }
}

std::span<const std::uint8_t> span_of(const py::bytes& b, std::string& storage) {
  storage = b;
  return {reinterpret_cast<const std::uint8_t*>(storage.data()), storage.size()};
}

py::dict stats_dict(const gyro::FrameDecoderStats& s) {
  py::dict frames;
  for (std::size_t i = 0; i < gyro::kFrameKindCount; ++i) frames[kKindNames[i]] = s.frames[i];
  py::dict d;
  d["frames"] = frames;
  d["bytes_fed"] = s.bytes_fed;
  d["bytes_in_frames"] = s.bytes_in_frames;
  d["bytes_skipped"] = s.bytes_skipped;
  d["resyncs"] = s.resyncs;
  d["crc_failures"] = s.crc_failures;
  d["paper_rejected"] = s.paper_rejected;
  d["ambiguous"] = s.ambiguous;
  d["truncated"] = s.truncated;
  d["bursts"] = s.bursts;
  return d;
}

py::list decode(py::object data) {
  std::string storage;
  const auto bytes = span_of(bytes_of(data), storage);
  gyro::FrameDecoder dec;
  std::vector<gyro::DecodedFrame> frames;
  dec.feed(bytes, frames);
  dec.finish(frames);
  return frames_list(frames);
}

}  // namespace

void bind_frames(py::module_& m) {
  m.def("decode", &decode, py::arg("data"),
        R"(Decodes a whole recorded byte stream from the device into frames.

``data`` is bytes-like. Returns a list of dicts, in stream order, each with
``kind`` (paper, extended, identity, calibration, ack, rate, temperature,
imu), ``offset`` (stream position of its first byte), ``size`` (bytes on the
wire) and the frame's fields (docs/protocol.md; paper and extended frames
also give ``yaw_deg``). Garbage and cut frames are skipped, never guessed
(use Decoder for the statistics, or to feed a live port in chunks).)");
  py::class_<gyro::FrameDecoder>(m, "Decoder",
                                 R"(The streaming frame decoder: feed() bytes in chunks of any size.

Call end_of_burst() when the line went quiet (a reply window ended) and
finish() at the end of the stream; each returns the frames it decided.
``stats`` counts frames per kind, skipped bytes, resyncs and CRC failures.)")
      .def(py::init<>())
      .def(
          "feed",
          [](gyro::FrameDecoder& d, py::object data) {
            std::string storage;
            const auto bytes = span_of(bytes_of(data), storage);
            std::vector<gyro::DecodedFrame> frames;
            d.feed(bytes, frames);
            return frames_list(frames);
          },
          py::arg("data"), "Decodes ``data``; returns the frames taken (a list of dicts, as decode()).")
      .def(
          "end_of_burst",
          [](gyro::FrameDecoder& d) {
            std::vector<gyro::DecodedFrame> frames;
            d.end_of_burst(frames);
            return frames_list(frames);
          },
          "The line went quiet: decides every buffered byte; returns the frames.")
      .def(
          "finish",
          [](gyro::FrameDecoder& d) {
            std::vector<gyro::DecodedFrame> frames;
            d.finish(frames);
            return frames_list(frames);
          },
          "End of the stream: as end_of_burst().")
      .def_property_readonly(
          "stats", [](const gyro::FrameDecoder& d) { return stats_dict(d.stats()); },
          "What the decoder did so far (a dict of counters).")
      .def_property_readonly("buffered", &gyro::FrameDecoder::buffered, "Bytes fed but not decided yet.");
}

}  // namespace gyrodrift
